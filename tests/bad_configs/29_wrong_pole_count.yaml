# expect: exit=2 message="spec.poles: got 3 poles; expected 2 poles"
# A shaft (order 1) has an incremental model of order 2, so it needs 2 poles, not 3.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.9, 0.1], [0.9, -0.1], [0.5, 0]]
