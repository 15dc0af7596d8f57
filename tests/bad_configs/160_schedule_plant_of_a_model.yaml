# expect: exit=2 message="schedule[0].plant: got a plant for a model"
# A model given as A, B, C, E is the same at every point; only a shaft's inertia and damping may change.
name: bad_config
plant:
  A: [[-0.0573]]
  B: [52.08]
  C: [1]
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
  settling_rule: envelope
mpc: {prediction_horizon: 6}
schedule:
  - {name: up_1_3, plant: {inertia: 0.025}}
