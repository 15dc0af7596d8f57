# expect: exit=2 message="controller: got an unknown key"
# controller is not a top-level section of the config.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
controller:
  kp: 1.0
