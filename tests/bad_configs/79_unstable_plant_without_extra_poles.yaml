# expect: exit=2 message="spec.extra_poles"
# Both open-loop poles are unstable, so the plant policy's extra pole (the faster open-loop pole) lies outside the unit circle; with extra_poles: plant a list must be given instead (the default, weights, places them).
name: bad_config
plant:
  A: [[1.0, 0.0], [1.0, 2.0]]
  B: [1.0, 0.0]
  C: [0.0, 1.0]
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
  extra_poles: plant
