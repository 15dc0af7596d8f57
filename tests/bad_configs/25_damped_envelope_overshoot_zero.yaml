# expect: exit=2 message="spec.settling_rule: got damped_envelope with overshoot 0"
# damped_envelope divides by sqrt(1 - zeta^2), which is 0 for overshoot 0.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0
  settling_time_s: 0.4
  settling_band: 0.02
  settling_rule: damped_envelope
