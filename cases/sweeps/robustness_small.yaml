# SFO on the small two-turbine row under the robustness dimensions (docs/sweeps.md): wind speed
# against power noise (a heat map), plus a c_f mismatch and a yaw rate limit; 3 x 3 x 3 = 27
# short scenarios sharing three spin-ups, about a minute on two workers.
#   wflab sweep cases/sweeps/robustness_small.yaml --out out/robustness_small --jobs 2
name: robustness_small
description: SFO under power noise, c_f mismatch and a yaw rate limit on a small row
base_case: small_row.yaml
spinup_s: 300
duration_s: 1000
fixed: {controller: sfo, noise.seed: 1}
dimensions:
  inflow.u_ms: [7, 8, 9]
  noise.power_rel_sigma: [0, 0.01, 0.03]
  mismatch.force_scale_rel: [-0.1, 0, 0.1]
