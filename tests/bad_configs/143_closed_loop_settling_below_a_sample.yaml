# expect: exit=3 message="the fastest design the search finds settles in"
# The closed_loop rule (the default) with a settling time of 0.1 samples: no sampled response settles before its first sample, and the refusal says how few samples the loop needs at the spec's overshoot.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.001
  settling_band: 0.02
