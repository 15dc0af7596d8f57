# expect: exit=2 message="spec.poles[0]: got [1, 0] (|z| = 1)"
# A pole on the unit circle is not asymptotically stable: refused like one outside it.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[1.0, 0.0], [0.5, 0]]
