# expect: exit=2 message="spec.overshoot: got a second 'overshoot' (first at line 9)"
# spec.overshoot is given twice; a YAML parser would silently keep only one.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  overshoot: 0.05
  settling_band: 0.02
