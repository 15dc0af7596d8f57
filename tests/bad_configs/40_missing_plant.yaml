# expect: exit=2 message="plant: got nothing (the key is missing)"
# The required section plant is missing.
name: bad_config
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
