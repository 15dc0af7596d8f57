# expect: exit=2 message="simulation.scenarios[0].torque_limit_Nm: got 1e-40; expected a limit a float holds (1.2e-38 to 3.4e38 N m) with header.scalar: float"
# A float runtime cannot hold the limit: refused at its own key, not as a header.scalar error.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
spec: {overshoot: 0.15, settling_time_s: 0.4}
simulation:
  scenarios:
    - {name: nominal, torque_limit_Nm: 1e-40}
