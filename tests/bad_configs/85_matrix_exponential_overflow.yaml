# expect: exit=2 message="plant (the matrix exponential of A T)"
# A T = 10000: the discrete plant exp(A T) overflows a double.
name: bad_config
plant:
  A: [[1000.0]]
  B: [1.0]
  C: [1.0]
  sample_time_s: 10
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
