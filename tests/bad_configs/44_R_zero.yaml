# expect: exit=2 message="weights.R"
# weights.R is zero; the MPC needs R > 0.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.8971, 0.1434], [0.8971, -0.1434]]
mpc:
  prediction_horizon: 6
  control_horizon: 1
weights:
  Q: [0.0198, 0.0124, 0.110, 0.0123, 0.0192, 0.1672]
  R: 0
