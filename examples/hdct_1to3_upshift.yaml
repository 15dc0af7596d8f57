# The paper's 1->3 upshift in pure electric drive (Section 4.1): the motor falls from 3058 rpm
# to the 3rd gear's speed; at most 15 % overshoot, settled within 50 rpm after 0.4 s.
# The sample time is not printed in the paper; 10 ms reproduces its poles (docs/theory.md).
name: hdct_sync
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
  settling_band_rpm: 50
  settling_rule: envelope
mpc:
  prediction_horizon: 6
  control_horizon: 1
observer:
  gain: 2.0                # L; eq. 21 needs 0 < L < 2/E_d = 3.84
simulation:
  duration_s: 2.0
  scenarios:
    - {name: nominal}                                        # Fig. 4
    - {name: disturbed, disturbance: paper}                  # eq. 22, MPC alone
    - {name: compensated, disturbance: paper, observer: true}  # Fig. 5, L = 2
