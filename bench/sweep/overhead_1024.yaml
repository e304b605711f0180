# 1024 one-step greedy scenarios with no spin-up: the coordinator's share of a sweep of many short
# rows, where rewriting results.{json,csv,md} as rows finish costs the most (docs/sweeps.md,
# "Results while it runs"): `wflab sweep bench/sweep/overhead_1024.yaml --out DIR --no-figures`.
name: overhead_1024
base_case: ../../cases/sweeps/small_row.yaml
duration_s: 1
fixed: {controller: greedy}
dimensions:
  inflow.u_ms: [6.00, 6.05, 6.10, 6.15, 6.20, 6.25, 6.30, 6.35, 6.40, 6.45, 6.50, 6.55, 6.60, 6.65, 6.70, 6.75, 6.80, 6.85, 6.90, 6.95, 7.00, 7.05, 7.10, 7.15, 7.20, 7.25, 7.30, 7.35, 7.40, 7.45, 7.50, 7.55, 7.60, 7.65, 7.70, 7.75, 7.80, 7.85, 7.90, 7.95, 8.00, 8.05, 8.10, 8.15, 8.20, 8.25, 8.30, 8.35, 8.40, 8.45, 8.50, 8.55, 8.60, 8.65, 8.70, 8.75, 8.80, 8.85, 8.90, 8.95, 9.00, 9.05, 9.10, 9.15]
  inflow.v_ms: [0.00, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50, 0.55, 0.60, 0.65, 0.70, 0.75]
