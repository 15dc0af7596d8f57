# expect: exit=2 message="plant.sample_time_s: got nothing (the key is missing)"
# plant.sample_time_s is missing.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
