# expect: exit=2 message="spec.overshoot: got it together with spec.poles"
# spec.poles and a transient spec (spec.overshoot) are both given.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  poles: [[0.8971, 0.1434], [0.8971, -0.1434]]
