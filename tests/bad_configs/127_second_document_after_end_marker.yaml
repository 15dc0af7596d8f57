# expect: exit=2 message="the file holds a second YAML document here; expected exactly one"
# A document end marker '...' and then more content: a second document, as after '---'.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0.15
  settling_time_s: 0.4
  settling_band: 0.02
...
name: second_config
