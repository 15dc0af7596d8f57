# expect: exit=2 message="spec.settling_time_s: got 1e+300 s"
# A settling time no run could show, and more samples than any count holds.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 1e300, settling_band_rpm: 50}
mpc: {prediction_horizon: auto, control_horizon: 1}
