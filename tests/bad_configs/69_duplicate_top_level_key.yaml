# expect: exit=2 message="name: got a second 'name' (first at line 3)"
# name is given twice at the top level.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
name: other_name
