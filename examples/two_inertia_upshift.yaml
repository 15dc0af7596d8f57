# The 1->3 upshift with a compliant shaft: motor inertia J1 and the gear-side inertia J2
# coupled by a torsional spring k and damper c (a third-order model, x = [w1, w2, twist]).
# The measured speed is the motor's. Same requirement as hdct_1to3_upshift.yaml, on the
# defaults: the closed_loop rule searches the dominant pair, and the weights place the two
# other poles (the torsional mode, damped) at least 3 times as fast (spec.extra_pole_factor).
# With the plant's own torsional poles (|z| = 0.98) the shaft rings: the closed_loop rule
# then finds no pair that meets the spec (extra_poles: plant, exit 3), and a formula rule's
# pair fails it in simulation (settling_rule: envelope, exit 5). Illustrative numbers, not
# from the paper.
name: two_inertia_sync
plant:
  # J1 = 0.0192, J2 = 0.05 kg m^2, k = 50 N m/rad, c = 0.05 N m s/rad, b = 0.0011 N m s/rad
  A: [[-2.6041666666666665, 2.6041666666666665, -2604.1666666666665],
      [1.0, -1.022, 1000.0],
      [1.0, -1.0, 0.0]]
  B: [52.083333333333336, 0.0, 0.0]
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
  settling_band_rpm: 50
mpc:
  prediction_horizon: 25
  control_horizon: 1
tuner:
  backend: ipopt
header:
  scalar: double           # this ECU computes in double
