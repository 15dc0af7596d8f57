# expect: exit=3 message="not controllable"
# plant.B is zero, so the input cannot move the plant and no gain can place the poles.
name: bad_config
plant:
  A: [[-0.05]]
  B: [0.0]
  C: [1.0]
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
