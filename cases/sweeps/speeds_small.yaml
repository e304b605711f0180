# The first sweep to try (a few seconds: 2 s measured in one process): SFO and greedy on a small
# two-turbine case at three wind speeds, each 1000 s after a shared 300 s greedy spin-up per wind
# speed.
#   wflab sweep cases/sweeps/speeds_small.yaml --out out/speeds_small --jobs 2
name: speeds_small
description: SFO and greedy at three wind speeds on a small two-turbine row
base_case: small_row.yaml
spinup_s: 300
duration_s: 1000
dimensions:
  inflow.u_ms: [7, 8, 9]
  controller: [greedy, sfo]
