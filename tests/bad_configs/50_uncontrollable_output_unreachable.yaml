# expect: exit=3 message="not controllable"
# The input drives only x1 and the output is the decoupled x2, so the input cannot reach the output.
name: bad_config
plant:
  A: [[-1.0, 0.0], [0.0, -2.0]]
  B: [1.0, 0.0]
  C: [0.0, 1.0]
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
