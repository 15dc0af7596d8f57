# expect: exit=2 message="spec.settling_band: got 1; expected a fraction of the step in (0, 1)"
# spec.settling_band 1 is the whole step, not a fraction below 1.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 1
