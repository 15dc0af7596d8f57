# expect: exit=2 message="131_robustness_unknown_key.yaml:7: robustness.sample"
# A misspelt key of the robustness section: refused with the allowed keys and a "did you mean".
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  sample: 100
