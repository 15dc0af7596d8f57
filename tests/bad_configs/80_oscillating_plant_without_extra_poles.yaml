# expect: exit=2 message="spec.extra_poles: got plant (the slowest poles of Ad are the complex pair"
# The slowest open-loop poles are a complex pair, so the dominant pair cannot replace one real pole; spec.extra_poles must be given.
name: bad_config
plant:
  A: [[0.0, 1.0], [-100.0, -0.1]]
  B: [0.0, 1.0]
  C: [1.0, 0.0]
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
