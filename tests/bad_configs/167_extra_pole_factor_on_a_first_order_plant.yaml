# expect: exit=2 message="spec.extra_pole_factor: got 7 on a plant of order 1"
# A first-order plant's loop has only the dominant pair, so a bound on extra poles would be silently ignored.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  extra_pole_factor: 7
