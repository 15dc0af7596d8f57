# expect: exit=2 message="observer.gain: got L E_d = 0"
# L = 0 is at the edge of eq. 21: |1 - L E_d| = 1, the estimate never converges.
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
observer: {gain: 0}
