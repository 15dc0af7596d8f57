# expect: exit=2 message="tuner.r: got 1e+300; expected a weight from 1e-150 to 1e150"
# R = 1e300 I would overflow once the weights are scaled by it.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.8971, 0.1434], [0.8971, -0.1434]]
mpc:
  prediction_horizon: 6
tuner: {r: 1e300}
