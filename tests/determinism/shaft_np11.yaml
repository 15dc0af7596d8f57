# A light shaft at 5 ms where NLopt's centre solve once stopped with NLOPT_FAILURE and emitted
# weights of 9.1e-12 (issue: the exact analytic centre).
name: shaft_np11
plant: {inertia: 0.05, damping: 0.004, sample_time_s: 0.005}
spec: {overshoot: 0.08, settling_time_s: 0.25, settling_band: 0.02, settling_rule: envelope}
mpc: {prediction_horizon: 11, control_horizon: 1}
simulation: {duration_s: 1.0}
