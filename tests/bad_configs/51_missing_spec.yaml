# expect: exit=2 message="spec: got nothing (the key is missing)"
# The required section spec is missing.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
