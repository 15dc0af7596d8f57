# expect: exit=2 message="spec.overshoot: got '0.15' (tagged"
# spec.overshoot carries an explicit YAML tag (!!float).
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: !!float 0.15
  settling_time_s: 0.4
  settling_band: 0.02
