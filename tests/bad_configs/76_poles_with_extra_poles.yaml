# expect: exit=2 message="spec.extra_poles: got it together with spec.poles"
# spec.extra_poles only completes a transient spec; with spec.poles every pole is given already.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.9, 0.1], [0.9, -0.1]]
  extra_poles: [[0.5, 0]]
