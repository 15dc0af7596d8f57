# expect: exit=2 message="mpc.prediction_horizon: got '6.0'; expected a whole number"
# mpc.prediction_horizon is a decimal 6.0 where a whole number is expected.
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
  prediction_horizon: 6.0
