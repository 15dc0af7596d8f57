# expect: exit=2 message="name: got 'double'"
# A C keyword cannot prefix header symbols.
name: double
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.8971, 0.1434], [0.8971, -0.1434]]

