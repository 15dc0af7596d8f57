# expect: exit=2 message="YAML syntax error"
# The flow sequence of spec.poles is never closed.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.9, 0.1], [0.9, -0.1]
