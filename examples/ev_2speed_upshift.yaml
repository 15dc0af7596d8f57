# A 2-speed EV upshift designed for its motor: 1st to 2nd gear, the motor falls from 6000 rpm
# to 6000 x 7 / 11 rpm; at most 10 % overshoot, within 30 rpm after 0.3 s. The motor gives
# +-400 N m, changes its torque by at most 20 000 N m/s, and is limited to 150 kW above its base
# speed; the design keeps room for a disturbance torque of up to 20 N m. The closed_loop rule
# (the default) takes the gentlest design that keeps all of it, and auto the smallest horizon
# that realizes it (docs/config.md, actuator).
name: ev_2speed
plant:
  inertia: 0.065           # motor and first gear stage [kg m^2]
  damping: 0.002           # [N m s/rad]
  sample_time_s: 0.005
shift:
  motor_speed_rpm: 6000
  from_ratio: 11.0
  to_ratio: 7.0
  sync_tolerance_rpm: 30
spec:
  overshoot: 0.10
  settling_time_s: 0.3
  settling_band_rpm: 30
mpc:
  prediction_horizon: auto
  control_horizon: 1
actuator:
  torque_min_Nm: -400
  torque_max_Nm: 400
  torque_rate_max_Nm_per_s: 20000
  power_max_W: 150000
  disturbance_max_Nm: 20
