# expect: exit=2 message="actuator.power_max_W: got a power limit on a model given as A, B, C, E"
# A model's output need not be a speed, so the torque times it is no power.
name: bad_config
plant: {A: [[-0.0573]], B: [52.08], C: [1.0], E: [52.08], sample_time_s: 0.01}
step: {initial: 0, target: 100}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band: 0.02}
mpc: {prediction_horizon: auto, control_horizon: 1}
actuator: {power_max_W: 50000}
