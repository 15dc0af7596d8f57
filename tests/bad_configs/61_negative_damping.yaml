# expect: exit=2 message="plant.damping: got -0.0011; expected a finite damping >= 0"
# plant.damping is negative.
name: bad_config
plant:
  inertia: 0.0192
  damping: -0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
