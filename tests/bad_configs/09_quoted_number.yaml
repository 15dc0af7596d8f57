# expect: exit=2 message="plant.sample_time_s: got '0.01' (quoted, so a string)"
# plant.sample_time_s is a quoted string, not a number.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: "0.01"
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
