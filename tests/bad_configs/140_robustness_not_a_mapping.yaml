# expect: exit=2 message="140_robustness_not_a_mapping.yaml:6: robustness: got"
# The section is a mapping of its keys, not a sample count.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness: 100
