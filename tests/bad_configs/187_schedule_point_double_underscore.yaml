# expect: exit=2 message="schedule[1].name: got 'up__3_5'; expected a C identifier of at most 31 characters (letters, digits and _, starting with a letter, no __"
# The index macro FOUR_SHIFT_POINT_UP__3_5 would hold a double underscore, reserved in C++.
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
schedule:
  - name: up_1_3
  - name: up__3_5
    plant: {inertia: 0.0214}
