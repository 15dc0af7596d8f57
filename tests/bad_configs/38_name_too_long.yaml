# expect: exit=2 message="name: got 'a_name_of_thirty_two_characters_'; expected a C identifier of at most 31 characters"
# name has 32 characters, one more than allowed.
name: a_name_of_thirty_two_characters_
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
