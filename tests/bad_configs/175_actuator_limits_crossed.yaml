# expect: exit=2 message="actuator.torque_max_Nm: got -300 with torque_min_Nm 2500"
# The two limits swapped: the largest torque must lie above the least.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50}
mpc: {prediction_horizon: auto, control_horizon: 1}
actuator: {torque_min_Nm: 2500, torque_max_Nm: -300}
