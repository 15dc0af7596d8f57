# expect: exit=2 message="simulation.scenarios.x.observer: got false together with observer_gain"
# A gain means the observer runs; false contradicts it.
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
simulation: {scenarios: [{name: x, observer: false, observer_gain: 2}]}
