# Grid-resolution mismatch: SFO with its own model on the plant's grid (none) or on a coarser one
# (small_row_coarse.yaml, 20 x 11 against 30 x 16), at three wind speeds; 6 short scenarios.
#   wflab sweep cases/sweeps/model_grid_small.yaml --out out/model_grid_small
name: model_grid_small
description: SFO with a model on the plant's grid and on a coarser one
base_case: small_row.yaml
spinup_s: 300
duration_s: 1000
fixed: {controller: sfo}
dimensions:
  inflow.u_ms: [7, 8, 9]
  mismatch.case: [none, small_row_coarse.yaml]
