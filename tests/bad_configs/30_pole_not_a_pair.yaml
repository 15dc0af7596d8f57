# expect: exit=2 message="spec.poles[0]: got '0.9'; expected a [re, im] pair"
# spec.poles is a flat list of numbers instead of a list of [re, im] pairs.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [0.9, 0.8]
