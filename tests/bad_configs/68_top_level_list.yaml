# expect: exit=2 message="the top level: got a list; expected a mapping"
# The whole config is a list of one mapping instead of a mapping.
- name: bad_config
  plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
  spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band: 0.02}
