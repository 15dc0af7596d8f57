# expect: exit=2 message="header.section: got '.init_array'; expected a linker section name of your own"
# The start-up code runs each word of .init_array as a function: the struct there crashes the ECU.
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
  section: .init_array
