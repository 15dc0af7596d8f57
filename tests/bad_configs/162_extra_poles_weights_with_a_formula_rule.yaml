# expect: exit=2 message="spec.extra_poles: got weights with settling_rule: envelope"
# Only the closed_loop rule searches the dominant pair that the weights place the other poles around.
name: bad_config
plant:
  A: [[-0.057291666666666664, 52.083333333333336], [0.0, -200.0]]
  B: [0.0, 200.0]
  C: [1.0, 0.0]
  E: [52.083333333333336, 0.0]
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_rule: envelope
  extra_poles: weights
