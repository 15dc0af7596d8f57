# expect: exit=2 message="schedule: got a mapping; expected a list"
# The schedule is a list of operating points, not a mapping of them.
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
  settling_rule: envelope
mpc: {prediction_horizon: 6}
schedule:
  up_1_3: {shift: {motor_speed_rpm: 3058}}
