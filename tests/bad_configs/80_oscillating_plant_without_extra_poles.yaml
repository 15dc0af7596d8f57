# expect: exit=2 message="spec.extra_poles: got plant (the slowest poles of Ad are the complex pair"
# With extra_poles: plant, the slowest open-loop poles are a complex pair, so the dominant pair cannot replace one real pole; with extra_poles: plant a list must be given instead (the default, weights, places them).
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
  extra_poles: plant
