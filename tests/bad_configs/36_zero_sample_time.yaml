# expect: exit=2 message="plant.sample_time_s: got 0; expected a finite time > 0"
# plant.sample_time_s is zero.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
