# The robustness study of `make bench-robustness` (docs/sweeps.md): SFO, ESC and AMPC-RTI on the
# paper case, each with the paper's run length, unperturbed and with one of: the controller's c_f
# 10 % high, 10 % low, 1 % Gaussian noise on the powers it sees, a 0.3 deg/s yaw rate limit.
# 15 scenarios after one shared 6000 s greedy spin-up; hours on two cores (ESC's 40000 s runs
# dominate). robustness_paper_short.yaml is the same study with shorter runs.
name: robustness_paper
description: SFO, ESC, AMPC-RTI under c_f mismatch, power noise and a yaw rate limit (paper case)
base_case: ../paper_3x3.yaml
spinup_s: 6000
scenarios:
  - {controller: sfo, duration_s: 10000}
  - {controller: sfo, duration_s: 10000, mismatch.force_scale_rel: 0.1}
  - {controller: sfo, duration_s: 10000, mismatch.force_scale_rel: -0.1}
  - {controller: sfo, duration_s: 10000, noise.power_rel_sigma: 0.01}
  - {controller: sfo, duration_s: 10000, limits.yaw_rate_deg_s: 0.3}
  - {controller: esc, duration_s: 40000}
  - {controller: esc, duration_s: 40000, mismatch.force_scale_rel: 0.1}
  - {controller: esc, duration_s: 40000, mismatch.force_scale_rel: -0.1}
  - {controller: esc, duration_s: 40000, noise.power_rel_sigma: 0.01}
  - {controller: esc, duration_s: 40000, limits.yaw_rate_deg_s: 0.3}
  - {controller: ampc_rti, duration_s: 1000}
  - {controller: ampc_rti, duration_s: 1000, mismatch.force_scale_rel: 0.1}
  - {controller: ampc_rti, duration_s: 1000, mismatch.force_scale_rel: -0.1}
  - {controller: ampc_rti, duration_s: 1000, noise.power_rel_sigma: 0.01}
  - {controller: ampc_rti, duration_s: 1000, limits.yaw_rate_deg_s: 0.3}
