# expect: exit=2 message="spec.overshoot: got nothing (null)"
# spec.overshoot has no value (YAML null).
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot:
  settling_time_s: 0.4
  settling_band: 0.02
