# expect: exit=2 message="header.section: got '.bss.calibration'; expected a linker section name of your own"
# .bss and its .bss.NAME input sections are zero-filled at start-up: the gains would read as 0.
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
  section: .bss.calibration
