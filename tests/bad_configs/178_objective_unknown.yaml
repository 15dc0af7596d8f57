# expect: exit=2 message="spec.objective: got 'smooth'; expected peak_torque or peak_torque_rate"
# The design's objective is one of two named measures of its predicted step.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50, objective: smooth}
mpc: {prediction_horizon: auto, control_horizon: 1}
