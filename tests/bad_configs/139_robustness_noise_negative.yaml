# expect: exit=2 message="robustness.noise_std: got -0.1; expected a value >= 0"
# A standard deviation below zero.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  noise_std: -0.1
