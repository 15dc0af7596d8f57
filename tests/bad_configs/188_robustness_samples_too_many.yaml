# expect: exit=2 message="robustness.samples: got 1000000000; expected a whole number from 0 to 100000"
# A billion Monte Carlo runs would take hours and hold gigabytes: refused before any work.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  samples: 1000000000
