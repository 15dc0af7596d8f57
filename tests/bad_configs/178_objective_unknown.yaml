# expect: exit=2 message="spec.objective: got 'smooth'; expected peak_torque, peak_torque_rate or delay_margin"
# The design's objective is one of three named measures: two of its predicted step, one of its loop.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50, objective: smooth}
mpc: {prediction_horizon: auto, control_horizon: 1}
