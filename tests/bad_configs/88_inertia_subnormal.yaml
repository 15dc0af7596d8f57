# expect: exit=2 message="plant.inertia"
# plant.inertia 1e-320 is > 0 but 1/J overflows; the error must name plant.inertia, not plant.A or plant.B, which the file does not have.
name: bad_config
plant:
  inertia: 1e-320
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
