# expect: exit=2 message="spec.overshoot: got '.nan' (not finite)"
# spec.overshoot is .nan.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: .nan
  settling_time_s: 0.4
  settling_band: 0.02
