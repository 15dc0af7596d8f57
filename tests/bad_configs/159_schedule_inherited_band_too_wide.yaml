# expect: exit=2 message="schedule[0].spec.settling_band_rpm: got 50; expected a band in (0, 41.8492)"
# The top level's band of 50 rpm is inherited by a point whose shift steps the speed by 41.8 rpm only: the error names the point's key and is placed at the inherited key's line.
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
  settling_rule: envelope
mpc: {prediction_horizon: 6}
schedule:
  - name: up_small
    shift: {motor_speed_rpm: 100, from_ratio: 10.318, to_ratio: 6}
