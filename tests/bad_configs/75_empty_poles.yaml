# expect: exit=2 message="spec.poles: got 0 poles; expected 2 poles"
# spec.poles is an empty list.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: []
