# expect: exit=2 message="112_damping_scale_on_model.yaml:10: simulation.scenarios.wet.damping_scale"
# A damping mismatch needs a shaft plant; the error names the key that was set, at its line.
name: bad_config
plant: {A: [[-0.05]], B: [52.0], C: [1.0], sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
mpc: {prediction_horizon: 6}
simulation:
  scenarios:
    - {name: wet,
       damping_scale: 2}
