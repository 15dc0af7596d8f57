# expect: exit=2 message="simulation.substeps: got '20'; expected no substeps"
# The RK4 steps of earlier builds are gone: the plant is integrated exactly over each sample.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band_rpm: 50
simulation: {substeps: 20}
