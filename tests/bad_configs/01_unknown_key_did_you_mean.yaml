# expect: exit=2 message="spec.overshot: got an unknown key (did you mean 'overshoot'?)"
# spec.overshot is a misspelling of spec.overshoot.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
