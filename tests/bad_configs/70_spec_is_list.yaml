# expect: exit=2 message="spec: got a list; expected a mapping"
# spec is a list where a mapping of keys is expected.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec: [0.15, 0.4, 0.02]
