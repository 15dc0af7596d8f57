# expect: exit=2 message="header.section: got '.debug_calibration'; expected a linker section name of your own"
# The .debug family is debug information, never loaded into the ECU's memory.
name: hdct_sync
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
header:
  storage: calibration
  section: .debug_calibration
