# expect: exit=2 message="spec.extra_poles: got 2 poles; expected 1 poles"
# A plant of order 2 takes 1 extra pole (order + 1 - 2 dominant), not 2.
name: bad_config
plant:
  A: [[-1.0, 0.0], [1.0, -2.0]]
  B: [1.0, 0.0]
  C: [0.0, 1.0]
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
  extra_poles: [[0.5, 0], [0.4, 0]]
