# The paper example as JSON with ' : ' separators (Jackson's pretty print): valid YAML, and
# only three levels deep, though every key has a colon token of its own.
{
  "name" : "hdct_sync",
  "plant" : {
    "inertia" : 0.0192,
    "damping" : 0.0011,
    "sample_time_s" : 0.01
  },
  "shift" : {
    "motor_speed_rpm" : 3058,
    "from_ratio" : 27.806,
    "to_ratio" : 10.318,
    "sync_tolerance_rpm" : 50
  },
  "spec" : {
    "overshoot" : 0.15,
    "settling_time_s" : 0.4,
    "settling_band_rpm" : 50,
    "settling_rule" : "envelope"
  },
  "mpc" : {
    "prediction_horizon" : 6,
    "control_horizon" : 1
  },
  "observer" : {
    "gain" : 2.0
  },
  "simulation" : {
    "duration_s" : 2.0,
    "scenarios" : [
      {
        "name" : "nominal"
      },
      {
        "name" : "disturbed",
        "disturbance" : "paper"
      },
      {
        "name" : "compensated",
        "disturbance" : "paper",
        "observer" : true
      }
    ]
  }
}
