# expect: exit=2 message="shift.to_ratio: got 10.318; expected a ratio different from shift.from_ratio"
# from_ratio equals to_ratio, so the shift has no speed step to take settling_band_rpm as a fraction of.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift:
  motor_speed_rpm: 3058
  from_ratio: 10.318
  to_ratio: 10.318
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
