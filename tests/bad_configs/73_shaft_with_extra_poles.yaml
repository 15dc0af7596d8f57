# expect: exit=2 message="spec.extra_poles: got 1 pole; expected 0 poles"
# A shaft (order 1) has no room for extra poles: the dominant pair already fills the incremental model.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
  extra_poles: [[0.5, 0]]
