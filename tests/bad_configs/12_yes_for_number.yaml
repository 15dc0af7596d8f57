# expect: exit=2 message="plant.damping: got 'yes'"
# plant.damping is 'yes' (a YAML 1.1 boolean) where a number is expected.
name: bad_config
plant:
  inertia: 0.0192
  damping: yes
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
