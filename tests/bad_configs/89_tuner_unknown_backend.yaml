# expect: exit=2 message="tuner.backend: got 'cplex'; expected nlopt or ipopt"
# An unknown solver backend.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  poles: [[0.8971, 0.1434], [0.8971, -0.1434]]
mpc:
  prediction_horizon: 6
tuner: {backend: cplex}
