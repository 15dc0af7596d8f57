# expect: exit=2 message="spec.poles[0]: got [0.9, 0.1]; expected its complex conjugate"
# spec.poles[0] is complex but its conjugate 0.9 - 0.1i is not in the list.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.9, 0.1], [0.8, 0]]
