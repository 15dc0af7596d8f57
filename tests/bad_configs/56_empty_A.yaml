# expect: exit=2 message="plant.A: got 0x0"
# plant.A, B and C are empty lists (a plant of order 0).
name: bad_config
plant:
  A: []
  B: []
  C: []
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
