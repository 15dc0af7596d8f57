# expect: exit=2 message="simulation.scenarios.light.inertia_scale: got 1e-308; expected a factor that leaves the shaft a valid plant"
# A scale whose shaft is no plant (1/J not finite) is refused by every command, not only by sim.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec: {overshoot: 0.15, settling_time_s: 0.4, settling_band_rpm: 50}
simulation:
  scenarios:
    - {name: light, inertia_scale: 1e-308}
