# A config to sweep a calibration region (issue 13): the paper's 1->3 upshift
# (examples/hdct_1to3_upshift.yaml, same plant, shift and spec) on the default closed_loop
# settling rule, with the horizon found per point and the motor's torque held to 10 N m (the
# nominal run decides the verdict). Short settling times are then out of reach, and an
# overshoot of 0 needs a horizon of about 20 where any other needs 2. docs/studies.md shows the
# map this command draws:
#   mpctune sweep examples/sweep_region.yaml --set spec.overshoot=0:0.28:8 --set spec.settling_time_s=0.1:1.2:12 --csv region.csv --plot region.png
name: sweep_region
plant:
  inertia: 0.0192          # J_e,m [kg m^2], Table 1
  damping: 0.0011          # b_e,m [N m s/rad], Table 1
  sample_time_s: 0.01
shift:
  motor_speed_rpm: 3058    # 1-3 upshift point
  from_ratio: 27.806       # i_m,1
  to_ratio: 10.318         # i_m,3
  sync_tolerance_rpm: 50
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50    # no settling_rule: the closed_loop rule, the default
mpc:
  prediction_horizon: auto # the smallest Np at which the rule finds a design the weights realize
  control_horizon: 1
observer:
  gain: 2.0                # L; eq. 21 needs 0 < L < 2/E_d = 3.84
simulation:
  duration_s: 2.0
  scenarios:
    - {name: nominal, torque_limit_Nm: 10}  # the limit the design must live with
    - {name: compensated, disturbance: paper, observer: true, torque_limit_Nm: 10}
