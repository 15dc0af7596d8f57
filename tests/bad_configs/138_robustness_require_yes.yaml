# expect: exit=2 message="robustness.require: got 'yes'; expected true or false"
# YAML 1.1's yes is no boolean here.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  require: yes
