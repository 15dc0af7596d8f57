# expect: exit=2 message="schedule[1].name: got 'up_1_3' again"
# Point names are unique (each names an index macro of the header).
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
  - {name: up_1_3}
  - {name: up_1_3, shift: {motor_speed_rpm: 4000}}
