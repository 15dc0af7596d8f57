# expect: exit=2 message="verify.pole_tolerance: got -0.001; expected a value > 0"
# verify.pole_tolerance is negative.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
verify:
  pole_tolerance: -1.0e-3
