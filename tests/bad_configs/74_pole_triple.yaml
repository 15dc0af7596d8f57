# expect: exit=2 message="spec.poles[0]: got a list of 3 numbers; expected a [re, im] pair"
# spec.poles[0] has three numbers instead of [re, im].
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.9, 0.1, 0.0], [0.9, -0.1]]
