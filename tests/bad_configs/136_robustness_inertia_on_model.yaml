# expect: exit=2 message="136_robustness_inertia_on_model.yaml:7: robustness.inertia: got 0.2 with a model"
# An inertia mismatch needs a shaft plant: a model's A, B, C, E have no inertia to vary.
name: bad_config
plant: {A: [[-0.05]], B: [52.0], C: [1.0], sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
robustness:
  inertia: 0.2
