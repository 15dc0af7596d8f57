# expect: exit=2 message="mpc.contol_horizon: got an unknown key (did you mean 'control_horizon'?)"
# mpc.contol_horizon is a misspelling of mpc.control_horizon.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
mpc:
  prediction_horizon: 6
  contol_horizon: 1
