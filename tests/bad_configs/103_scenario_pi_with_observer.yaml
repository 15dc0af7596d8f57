# expect: exit=2 message="simulation.scenarios.x.observer: got true with a PI controller"
# The observer goes with the MPC only.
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
observer: {gain: 2}
simulation: {scenarios: [{name: x, observer: true, controller: {pi: {kp: 1, ki: 10}}}]}
