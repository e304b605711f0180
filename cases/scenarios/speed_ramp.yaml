# The wind speed ramps from 8 to 10 m/s over 600 s (times from the start of the run; `wflab bench
# --scenario speed_ramp` starts it at the end of its greedy spin-up).
name: speed_ramp
description: "8 m/s for 300 s, a ramp to 10 m/s over 600 s, then 10 m/s"
duration_s: 2400
inflow:
  schedule:
    - {t_s: 0, u_ms: 8.0}
    - {t_s: 300, u_ms: 8.0}
    - {t_s: 900, u_ms: 10.0}
