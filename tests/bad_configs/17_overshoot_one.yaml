# expect: exit=2 message="spec.overshoot: got 1; expected a fraction in [0, 1)"
# spec.overshoot 1 (100 %) is not below 1.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 1
  settling_time_s: 0.4
  settling_band: 0.02
