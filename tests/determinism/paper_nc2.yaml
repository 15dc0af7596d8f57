# The paper's shaft and poles with a control horizon of 2 (the nonconvex problem, on Ipopt).
name: paper_nc2
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec:
  poles: [[0.8971, 0.1434], [0.8971, -0.1434]]
mpc: {prediction_horizon: 10, control_horizon: 2}
tuner: {backend: ipopt}
