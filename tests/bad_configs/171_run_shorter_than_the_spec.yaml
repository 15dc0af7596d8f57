# expect: exit=2 message="simulation.duration_s: got 0.5 s with spec.settling_time_s 0.4 s"
# A response settled at 0.4 s stays settled for 0.1 s of a 0.5 s run, less than the last quarter that shows it settled.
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
simulation: {duration_s: 0.5}
