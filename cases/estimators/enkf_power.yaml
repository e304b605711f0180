# The EnKF of WFObs's filterSet_WES2018 (docs/estimation.md), power measurements only.
enkf:
  members: 50
  inflation: 1.025
  localization_m: 131
  process_noise_u: 1.0e-2
  process_noise_v: 1.0e-4
  initial_state: uniform
measurements:
  power: {sigma_w: 2.0e4}
