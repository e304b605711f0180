# A step in wind speed from 8 to 10 m/s (within one time step) at 600 s.
name: speed_step
description: "8 m/s, a step to 10 m/s at 600 s"
duration_s: 2400
inflow:
  schedule:
    - {t_s: 600, u_ms: 8.0}
    - {t_s: 601, u_ms: 10.0}
