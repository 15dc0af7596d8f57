# expect: exit=2 message="actuator: got limits with settling_rule: envelope"
# A formula rule chooses no design, so it cannot design for the drive's limits.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50, settling_rule: envelope}
mpc: {prediction_horizon: 6, control_horizon: 1}
actuator: {torque_min_Nm: -300, torque_max_Nm: 2500}
