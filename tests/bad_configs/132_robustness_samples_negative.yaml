# expect: exit=2 message="robustness.samples: got -5; expected a whole number from 0 to 100000"
# A negative Monte Carlo count.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  samples: -5
