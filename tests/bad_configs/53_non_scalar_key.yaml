# expect: exit=2 message="spec: got a key that is a list"
# A key of spec is a list ([a, b]) instead of a plain name.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  ? [overshoot, settling_time_s]
  : [0.15, 0.4]
