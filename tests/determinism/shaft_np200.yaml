# The paper's shaft and poles at the longest horizon of the set.
name: shaft_np200
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec:
  poles: [[0.8971, 0.1434], [0.8971, -0.1434]]
mpc: {prediction_horizon: 200, control_horizon: 1}
