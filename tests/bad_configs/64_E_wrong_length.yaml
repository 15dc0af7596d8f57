# expect: exit=2 message="plant.E: got 1 numbers; expected 2 numbers"
# plant.E has 1 entry for a plant of order 2.
name: bad_config
plant:
  A: [[-1.0, 0.0], [1.0, -2.0]]
  B: [1.0, 0.0]
  C: [0.0, 1.0]
  E: [1.0]
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
