# expect: exit=2 message="plant.A: got a mapping; expected a list"
# plant.A is a mapping where a list of rows is expected.
name: bad_config
plant:
  A: {row0: [-0.05]}
  B: [52.0]
  C: [1.0]
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
