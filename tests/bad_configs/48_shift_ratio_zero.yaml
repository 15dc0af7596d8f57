# expect: exit=2 message="shift.to_ratio: got 0; expected a finite value > 0"
# shift.to_ratio is zero.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift:
  motor_speed_rpm: 3058
  from_ratio: 27.806
  to_ratio: 0
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
