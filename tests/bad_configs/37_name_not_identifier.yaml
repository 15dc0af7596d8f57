# expect: exit=2 message="name: got 'hdct-sync'; expected a C identifier"
# name contains '-', so it is not a C identifier.
name: hdct-sync
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
