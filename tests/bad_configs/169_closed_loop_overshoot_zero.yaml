# expect: exit=3 message="asks a nominal step that does not overshoot in exact arithmetic"
# The two-inertia drive with an overshoot of 0: the weights place its torsional mode as a complex pair, so no loop the search finds is shown not to overshoot, and the refusal says how it is shown.
name: bad_config
plant:
  A: [[-2.6041666666666665, 2.6041666666666665, -2604.1666666666665], [1.0, -1.022, 1000.0], [1.0, -1.0, 0.0]]
  B: [52.083333333333336, 0.0, 0.0]
  C: [1.0, 0.0, 0.0]
  E: [0.0, 20.0, 0.0]
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0
  settling_time_s: 0.5
  settling_band_rpm: 50
mpc: {prediction_horizon: auto, control_horizon: 1}
