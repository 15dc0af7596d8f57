# expect: exit=2 message="schedule[0].plant.inertia: got -0.025"
# A point's plant is checked like the top level's.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
  settling_rule: envelope
mpc: {prediction_horizon: 6}
schedule:
  - name: up_1_3
    plant: {inertia: -0.025}
