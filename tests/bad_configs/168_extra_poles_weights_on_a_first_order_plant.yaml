# expect: exit=2 message="spec.extra_poles: got 'weights' on a plant of order 1"
# As with a list (bad config 73), a first-order plant has no extra poles to place.
name: bad_config
plant: {inertia: 0.0192, damping: 0.0011, sample_time_s: 0.01}
shift: {motor_speed_rpm: 3058, from_ratio: 27.806, to_ratio: 10.318}
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  extra_poles: weights
