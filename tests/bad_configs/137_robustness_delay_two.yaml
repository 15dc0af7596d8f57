# expect: exit=2 message="robustness.delay_samples: got 2; expected 0 or 1"
# The computation delay is none or one sample.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  delay_samples: 2
