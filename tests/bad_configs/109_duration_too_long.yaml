# expect: exit=2 message="simulation.duration_s: got 3e+07"
# 3e7 s at 10 ms would be 3e9 samples; at most 1e6.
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
simulation: {duration_s: 3e7}
