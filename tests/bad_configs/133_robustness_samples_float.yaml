# expect: exit=2 message="133_robustness_samples_float.yaml:7: robustness.samples: got '1.5'"
# A count with a decimal point: whole numbers have none.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  samples: 1.5
