# expect: exit=2 message="spec.overshoot: got a list; expected a finite decimal number"
# spec.overshoot is a list where a number is expected.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: [0.15]
  settling_time_s: 0.4
  settling_band: 0.02
