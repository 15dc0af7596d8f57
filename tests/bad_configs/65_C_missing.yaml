# expect: exit=2 message="plant.C: got nothing (the key is missing)"
# A model plant without its output row C.
name: bad_config
plant:
  A: [[-1.0, 0.0], [1.0, -2.0]]
  B: [1.0, 0.0]
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
