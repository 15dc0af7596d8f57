# expect: exit=2 message="name: got 'hdct__sync'; expected a C identifier of at most 31 characters (letters, digits and _, starting with a letter, no __"
# The default symbol prefix is the name in upper case: HDCT__SYNC_KY is reserved in C++.
name: hdct__sync
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
