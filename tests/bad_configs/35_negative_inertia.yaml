# expect: exit=2 message="plant.inertia: got -0.0192; expected a finite inertia > 0"
# plant.inertia is negative.
name: bad_config
plant:
  inertia: -0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
