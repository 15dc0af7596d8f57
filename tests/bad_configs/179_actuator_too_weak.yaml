# expect: exit=3 message="actuator: designs that meet the spec exist on"
# 5 N m cannot move this shaft by 1923 rpm in 0.4 s; the refusal names what the gentlest design needs.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50}
mpc: {prediction_horizon: auto, control_horizon: 1}
actuator: {torque_min_Nm: -5, torque_max_Nm: 5}
