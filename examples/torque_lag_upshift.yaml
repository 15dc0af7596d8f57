# The 1->3 upshift with the motor's torque built up through a first-order lag (tau = 5 ms): the
# paper's shaft J w' = T_act - b w plus tau T_act' = T_cmd - T_act, so x = [w, T_act]. Same
# requirement as hdct_1to3_upshift.yaml, with the defaults: the closed_loop rule prescribes
# the dominant pair only, the weights put the third pole (here near the lag's own,
# exp(-T/tau) = 0.1353) at least 3 times as fast; the design is the gentlest the weights
# realize at some horizon up to mpc.horizon_bound, and auto takes the smallest horizon that
# realizes it (docs/theory.md §4). Illustrative numbers, not from the paper.
name: torque_lag_sync
plant:
  # J = 0.0192 kg m^2, b = 0.0011 N m s/rad, tau = 0.005 s: A = [[-b/J, 1/J], [0, -1/tau]]
  A: [[-0.057291666666666664, 52.083333333333336], [0.0, -200.0]]
  B: [0.0, 200.0]
  C: [1.0, 0.0]
  E: [52.083333333333336, 0.0]
  sample_time_s: 0.01
shift:
  motor_speed_rpm: 3058
  from_ratio: 27.806
  to_ratio: 10.318
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
mpc:
  prediction_horizon: auto
  control_horizon: 1
