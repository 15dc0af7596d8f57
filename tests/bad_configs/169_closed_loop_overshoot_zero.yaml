# expect: exit=3 message="asks the response to stay below the target"
# The closed_loop rule (the default) with an overshoot of 0 and a settling time a critically damped loop meets: a loop that settles ends within rounding of the target, above or below it by chance, so an overshoot of 0 asks the response to stay below the target to the end of the run, and the refusal names the overshoot that admits a loop ending at the target.
name: bad_config
plant:
  inertia: 0.0192
  damping: 0.0011
  sample_time_s: 0.01
spec:
  overshoot: 0
  settling_time_s: 0.4
  settling_band: 0.02
