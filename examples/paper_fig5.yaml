# The paper's Fig. 5: the 1->3 upshift under the disturbance of eq. 22, with the observer at
# L = 0.5 and L = 2 (docs/validation.md). Plant, shift and spec as in hdct_1to3_upshift.yaml.
name: paper_fig5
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
  gain: 2.0
simulation:
  duration_s: 2.0
  scenarios:
    - {name: nominal}
    - {name: disturbed, disturbance: paper}
    - {name: observer_L0_5, disturbance: paper, observer_gain: 0.5}
    - {name: observer_L2, disturbance: paper, observer_gain: 2.0}
header:
  scalar: double           # the software-in-the-loop test runs this one in double
