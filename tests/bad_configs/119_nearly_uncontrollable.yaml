# expect: exit=3 message="not controllable: its controllability matrix has condition number"
# Two modes 1e-6 apart driven by one input: sigma_min <= 1e-10 sigma_max counts as uncontrollable.
name: bad_config
plant:
  A: [[-1.0, 0.0], [0.0, -1.000001]]
  B: [1.0, 1.0]
  C: [1.0, 0.0]
  sample_time_s: 0.01
spec:
  poles: [[0.9, 0.1], [0.9, -0.1], [0.8, 0.0]]
