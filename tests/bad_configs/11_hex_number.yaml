# expect: exit=2 message="plant.inertia: got '0x10' (hexadecimal or octal)"
# plant.inertia is written in hexadecimal.
name: bad_config
plant:
  inertia: 0x10
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
