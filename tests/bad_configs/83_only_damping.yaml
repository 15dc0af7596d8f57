# expect: exit=2 message="plant.inertia: got nothing (the key is missing)"
# A shaft plant with damping but no inertia.
name: bad_config
plant:
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
