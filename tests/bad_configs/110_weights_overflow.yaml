# expect: exit=2 message="weights: got Q and R whose gain is not finite"
# Q entries of 1e308 overflow H = Su^T Q Su + R.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
mpc: {prediction_horizon: 6}
weights: {Q: [1e308, 1e308, 1e308, 1e308, 1e308, 1e308], R: 1}
