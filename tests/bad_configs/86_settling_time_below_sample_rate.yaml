# expect: exit=3 message="spec.settling_time_s"
# A 0.02 s settling time at T = 0.01 s needs omega_d T = 3.24 > pi: the dominant poles alias and the spec cannot be met at this sample time.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.02
  settling_band: 0.02
  settling_rule: envelope   # the formula's limit (the closed_loop rule meets this spec)
