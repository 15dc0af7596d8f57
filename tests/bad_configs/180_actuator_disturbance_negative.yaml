# expect: exit=2 message="actuator.disturbance_max_Nm: got -2; expected a value >= 0"
# The disturbance bound is a size: at most D N m either way.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50}
mpc: {prediction_horizon: auto, control_horizon: 1}
actuator: {torque_min_Nm: -30, torque_max_Nm: 30, disturbance_max_Nm: -2}
