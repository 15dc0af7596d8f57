# expect: exit=2 message="spec.settling_band_rpm: got 50 rpm without a shift"
# spec.settling_band_rpm needs a shift: section to turn rpm into a fraction of the step.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
