# expect: exit=2 message="plant: got both a shaft (inertia, damping) and a model (A, B, C, E)"
# plant gives both inertia and a state-space matrix A.
name: bad_config
plant:
  inertia: 0.0192
  A: [[-0.05]]
  B: [52.0]
  C: [1.0]
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
