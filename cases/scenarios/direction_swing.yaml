# A slow swing of the wind direction by +-3 deg at 8 m/s (WFSim's lateral boundaries are open, so
# only small directions are meaningful: wfsim-model.md §10).
name: direction_swing
description: "8 m/s, the direction 0 -> +3 deg (600 s) -> -3 deg (1200 s) -> 0 (600 s)"
duration_s: 2400
inflow:
  schedule:
    - {t_s: 0, speed_ms: 8.0, direction_deg: 0.0}
    - {t_s: 600, speed_ms: 8.0, direction_deg: 3.0}
    - {t_s: 1800, speed_ms: 8.0, direction_deg: -3.0}
    - {t_s: 2400, speed_ms: 8.0, direction_deg: 0.0}
