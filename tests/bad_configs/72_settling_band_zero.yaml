# expect: exit=2 message="spec.settling_band: got 0; expected a fraction of the step in (0, 1)"
# spec.settling_band is zero (an envelope can never reach a zero band).
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0
