# expect: exit=3 message="the controllability matrix is too ill-conditioned (condition number"
# Two modes 1e-3 apart: controllable, but cond = 1.5e8 and the placed poles miss by 4e-6 > 1e-6.
name: bad_config
plant:
  A: [[-1.0, 0.0], [0.0, -1.001]]
  B: [1.0, 1.0]
  C: [1.0, 0.0]
  sample_time_s: 0.01
spec:
  poles: [[0.9, 0.1], [0.9, -0.1], [0.8, 0.0]]
