# Turbine T5 (the middle of the paper farm) trips for 600 s at a constant 8 m/s: the plant holds
# its C'_T at 0 from 600 s to 1200 s after the start, whatever the controller asks (docs/estimation.md,
# Faults). The greedy baseline trips too.
name: trip_t5
description: "8 m/s; T5 trips (C'_T 0) from 600 s to 1200 s"
duration_s: 3000
inflow:
  schedule:
    - {t_s: 0, u_ms: 8.0}
faults:
  - {type: trip, turbine: 5, from_s: 600, to_s: 1200}
