# The paper's Fig. 8: MPC with the observer (L = 2) against two PI baselines, all under the
# disturbance of eq. 22. The PI gains are ours (the paper prints none): PI 1 places the
# continuous PI loop J s^2 + (b + kp) s + ki at the spec's zeta and omega_n; PI 2 has a quarter of its ki.
name: paper_fig8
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
    - {name: mpc_observer, disturbance: paper, observer: true}
    # kp = 2 zeta omega_n J - b = 0.3493, ki = omega_n^2 J = 5.982 (zeta 0.516931, omega_n 17.6511)
    - {name: pi_1, disturbance: paper, controller: {pi: {kp: 0.3493, ki: 5.982}}}
    - {name: pi_2, disturbance: paper, controller: {pi: {kp: 0.3493, ki: 1.4955}}}
