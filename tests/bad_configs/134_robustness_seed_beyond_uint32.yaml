# expect: exit=2 message="robustness.seed: got '4294967296' (too large); expected a whole number in [0, 4294967295]"
# A seed is a 32-bit unsigned integer (mt19937's seed).
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  seed: 4294967296
