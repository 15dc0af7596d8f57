# The 1->3 upshift with a compliant shaft: motor inertia J1 and the gear-side inertia J2
# coupled by a torsional spring k and damper c (a  [[-2.6041666666666665, 2.6041666666666665, -2604.1666666666665],
      [1.0, -1.022, 1000.0],
      [1.0, -1.0, 0.0]]
  B: [52.083333333333168, 0.0, 0.0]
  C: [1.0, 0.0, 0.0]
  E: [0.0, 20.0, 0.0]
  sample_time_s: 0.01
shift:
  motor_speed_rpm: 3058
  from_ratio: 27.806
  to_ratio: 10.318
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 5ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ0
  extra_poles: [[0.76, 0.52], [0.76, -0.52]]   # the torsional mode, damped
mpc:
  prediction_horizon: 25
  control_horizon: 1
tuner:
  backend: ipopt
header:
  scalar: double           # this ECU computes in double
