# expect: exit=2 message="header.prefix: got 'HDCT_' (5 characters); expected a C identifier of at most 17 characters (letters, digits and _, starting with a letter, not ending with _, no __)"
# HDCT_ makes HDCT__KY and HDCT__GAINS_H: a double underscore, reserved in C++.
name: hdct_sync
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
header:
  prefix: HDCT_
