# expect: exit=2 message="spec.margin: got 0.5; expected a share of each requirement in [0, 0.5)"
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  margin: 0.5
