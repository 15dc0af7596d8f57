# expect: exit=2 message="plant.inertia: got '1e999' (outside the range of a double)"
# plant.inertia 1e999 does not fit in a double.
name: bad_config
plant:
  inertia: 1e999
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
