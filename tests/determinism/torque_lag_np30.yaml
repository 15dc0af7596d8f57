# The paper's shaft behind a first-order torque lag (tau = 5 ms): x = [w, T_act].
name: torque_lag_np30
plant:
  A: [[-0.057291666666666664, 52.083333333333336], [0.0, -200.0]]
  B: [0.0, 200.0]
  C: [1.0, 0.0]
  E: [52.083333333333336, 0.0]
  sample_time_s: 0.01
spec:
  poles: [[0.9472, 0.0], [0.4786, 0.0], [0.1353, 0.0]]   # those of Q = 0.0005 I, R = 1 at Np = 30
mpc: {prediction_horizon: 30, control_horizon: 1}
