# expect: exit=2 message="spec.settling_band_rpm: got it together with spec.settling_band"
# spec.settling_band and spec.settling_band_rpm are both given.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
shift:
  motor_speed_rpm: 3058
  from_ratio: 27.806
  to_ratio: 10.318
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
  settling_band_rpm: 50
