# expect: exit=2 message="plant: got neither inertia/damping nor A/B/C"
# plant has only a sample time: neither a shaft nor a state-space model.
name: bad_config
plant:
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
