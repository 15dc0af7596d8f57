# expect: exit=2 message="robustness.inertia: got 1; expected a fraction in [0, 1)"
# A mismatch of 100 % would allow a zero inertia.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  inertia: 1
