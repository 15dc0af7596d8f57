# A gain schedule over four shifts of the hybrid DCT (issue 13): two upshifts and the two
# downshifts back. The top level is the paper's 1-3 upshift (examples/hdct_1to3_upshift.yaml);
# each point below overrides only what differs at its shift: the speeds and ratios, and the
# motor-side inertia, which depends on the gear and clutch state. The fifth-gear ratio and the
# inertias other than the paper's 0.0192 kg m^2 are illustrative, not from the paper.
#   mpctune tune examples/four_shift_schedule.yaml --header four_shift.h
name: four_shift
plant:
  inertia: 0.0192          # J_e,m [kg m^2], Table 1
  damping: 0.0011          # b_e,m [N m s/rad], Table 1
  sample_time_s: 0.01
shift:
  motor_speed_rpm: 3058    # 1-3 upshift point
  from_ratio: 27.806       # i_m,1
  to_ratio: 10.318         # i_m,3
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
  settling_rule: envelope
mpc:
  prediction_horizon: auto # the smallest Np whose weights reproduce each point's gain
  control_horizon: 1
observer:
  gain: 2.0                # L, the same at every point; eq. 21 holds at each one's E_d
simulation:
  duration_s: 2.0
  scenarios:
    - {name: nominal}
    - {name: compensated, disturbance: paper, observer: true}
schedule:
  - name: up_1_3           # the top level as it is
  - name: up_3_5
    shift: {motor_speed_rpm: 4200, from_ratio: 10.318, to_ratio: 6.2}
    plant: {inertia: 0.0214}
  - name: down_3_1
    shift: {motor_speed_rpm: 1300, from_ratio: 10.318, to_ratio: 27.806}
    spec: {overshoot: 0.1}
  - name: down_5_3
    shift: {motor_speed_rpm: 1800, from_ratio: 6.2, to_ratio: 10.318}
    plant: {inertia: 0.0214}
    spec: {overshoot: 0.1}
