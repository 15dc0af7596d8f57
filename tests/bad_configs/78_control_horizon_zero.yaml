# expect: exit=2 message="mpc.control_horizon: got 0; expected an integer in [1, 6]"
# mpc.control_horizon is zero.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
mpc:
  prediction_horizon: 6
  control_horizon: 0
