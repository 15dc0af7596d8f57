# expect: exit=2 message="spec.margin: got 0.1 with settling_rule: envelope; expected settling_rule: closed_loop"
# spec.margin is slack kept in the closed_loop rule's prediction; a formula rule has none to keep.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_rule: envelope
  margin: 0.1
