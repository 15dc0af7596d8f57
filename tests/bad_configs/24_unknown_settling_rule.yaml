# expect: exit=2 message="spec.settling_rule: got 'exponential'; expected closed_loop, envelope, damped_envelope or classic"
# spec.settling_rule is not one of the known rules.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
  settling_rule: exponential
