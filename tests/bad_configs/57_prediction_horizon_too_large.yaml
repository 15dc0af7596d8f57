# expect: exit=2 message="mpc.prediction_horizon: got 1001; expected an integer in [1, 1000]"
# mpc.prediction_horizon exceeds the largest supported horizon 1000.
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
  prediction_horizon: 1001
