# expect: exit=2 message="header.prefix: got 'MPCTUNE_RT' (10 characters); expected a C identifier"
# The runtime's own names: MPCTUNE_RT_ZERO and the other macros would be defined twice.
name: hdct_sync
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
header:
  prefix: MPCTUNE_RT
