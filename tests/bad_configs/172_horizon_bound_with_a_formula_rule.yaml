# expect: exit=2 message="mpc.horizon_bound: got 40 where no design is searched over horizons"
# Only the closed_loop rule at Nc = 1 chooses its design among the horizons up to the bound.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
  settling_rule: envelope
mpc: {prediction_horizon: auto, control_horizon: 1, horizon_bound: 40}
