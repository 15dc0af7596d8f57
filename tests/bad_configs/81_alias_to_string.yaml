# expect: exit=2 message="spec.settling_time_s: got 'bad_config'"
# spec.settling_time_s is an alias of the name (a string).
name: &n bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: *n
  settling_band: 0.02
