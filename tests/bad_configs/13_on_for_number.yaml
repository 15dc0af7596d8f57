# expect: exit=2 message="spec.overshoot: got 'on'"
# spec.overshoot is 'on' (a YAML 1.1 boolean) where a number is expected.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: on
  settling_time_s: 0.4
  settling_band: 0.02
