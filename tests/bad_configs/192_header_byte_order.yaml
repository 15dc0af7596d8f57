# expect: exit=2 message="header.byte_order: got 'network'; expected little or big"
# The ECU's byte order is named as the A2L states it in words of its own: little or big endian.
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
  byte_order: network
