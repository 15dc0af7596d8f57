# expect: exit=2 message="weights.R: got 3 entries; expected es"
# weights.R has 3 entririzon 2.
name: bad_config
plant:
  inertia: 5.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.8971, 0.1434], [0.8971, -0.1434]]
mpc:
  prediction_horizon: 2
  control_horizon: 2
weights:
  Q: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
  R: [1.0, 1.0, 1.0]
