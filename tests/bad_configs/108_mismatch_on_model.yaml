# expect: exit=2 message="simulation.scenarios.heavy.inertia_scale"
# An inertia mismatch needs a shaft plant; a model given as A, B, C has no inertia to scale.
name: bad_config
plant: {A: [[-0.05]], B: [52.0], C: [1.0], sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
mpc: {prediction_horizon: 6}
simulation: {scenarios: [{name: heavy, inertia_scale: 1.2}]}
