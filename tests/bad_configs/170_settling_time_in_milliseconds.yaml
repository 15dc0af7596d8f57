# expect: exit=2 message="spec.settling_time_s: got 300 s, 30000 samples at T = 0.01 s"
# 300 meant as milliseconds: a settling time no run of this spec would show (at most 1000 samples).
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 300
  settling_band_rpm: 50
