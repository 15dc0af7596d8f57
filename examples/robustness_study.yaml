# A robustness study of the paper's 1->3 upshift (examples/hdct_1to3_upshift.yaml, same plant,
# shift, spec and horizons): the nominal step on 200 plants whose motor-side inertia is off by
# up to 2 % and whose damping by up to 50 %, with measurement noise, plus the four corners of
# that box, and the stability margins of the nominal loop. docs/robustness.md shows its output.
name: hdct_sync
plant:
  inertia: 0.0192          # J_e,m [kg m^2], Table 1
  damping: 0.0011          # b_e,m [N m s/rad], Table 1
  sample_time_s: 0.01
shift:
  motor_speed_rpm: 3058
  from_ratio: 27.806
  to_ratio: 10.318
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
  settling_rule: envelope  # the paper's formula design, as in hdct_1to3_upshift.yaml
mpc:
  prediction_horizon: 6
  control_horizon: 1
robustness:
  samples: 200
  seed: 1
  inertia: 0.02            # J within +-2 %
  damping: 0.5             # b within +-50 %
  noise_std: 0.5           # speed sensor noise [rad/s], about 4.8 rpm
  require: false           # report only; true makes tune fail (exit 5) unless every run passes
