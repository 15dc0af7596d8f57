# expect: exit=2 message="spec.settling_time_s"
# spec.settling_time_s 1e18 puts the dominant poles at z = 1 to double precision; the error must name the key that was given.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 1e18
  settling_band: 0.02
  settling_rule: envelope   # the formula's limit (the closed_loop rule meets this spec)
