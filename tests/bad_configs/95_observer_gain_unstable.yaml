# expect: exit=2 message="observer.gain: got L E_d = 2.08"
# L = 4 is outside eq. 21's range 0 < L < 2/E_d = 3.84.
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
observer: {gain: 4}
