# expect: exit=2 message="spec.overshoot: got -0.1; expected a fraction in [0, 1)"
# spec.overshoot is negative.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: -0.1
  settling_time_s: 0.4
  settling_band: 0.02
