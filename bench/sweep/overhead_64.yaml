# 64 one-step greedy scenarios with no spin-up: almost all of the time is the coordinator's and
# the process's (bench/sweep/scaling.sh measures the overhead per scenario).
name: overhead_64
base_case: ../../cases/sweeps/small_row.yaml
duration_s: 1
fixed: {controller: greedy}
dimensions:
  inflow.u_ms: [6.0, 6.1, 6.2, 6.3, 6.4, 6.5, 6.6, 6.7, 6.8, 6.9, 7.0, 7.1, 7.2, 7.3, 7.4, 7.5]
  inflow.v_ms: [0, 0.1, 0.2, 0.3]
