# A short version of cases/sweeps/robustness_paper.yaml (make bench-robustness-short): the same
# 15 scenarios with the run lengths cut (SFO 1000 s, ESC 4000 s, AMPC-RTI 300 s) after the same
# 6000 s greedy spin-up. A first look, not converged: ESC in particular needs its 40000 s.
name: robustness_paper_short
description: (short runs) SFO, ESC, AMPC-RTI under c_f mismatch, power noise and a yaw rate limit (paper case)
base_case: ../paper_3x3.yaml
spinup_s: 6000
scenarios:
  - {controller: sfo, duration_s: 1000}
  - {controller: sfo, duration_s: 1000, mismatch.force_scale_rel: 0.1}
  - {controller: sfo, duration_s: 1000, mismatch.force_scale_rel: -0.1}
  - {controller: sfo, duration_s: 1000, noise.power_rel_sigma: 0.01}
  - {controller: sfo, duration_s: 1000, limits.yaw_rate_deg_s: 0.3}
  - {controller: esc, duration_s: 4000}
  - {controller: esc, duration_s: 4000, mismatch.force_scale_rel: 0.1}
  - {controller: esc, duration_s: 4000, mismatch.force_scale_rel: -0.1}
  - {controller: esc, duration_s: 4000, noise.power_rel_sigma: 0.01}
  - {controller: esc, duration_s: 4000, limits.yaw_rate_deg_s: 0.3}
  - {controller: ampc_rti, duration_s: 300}
  - {controller: ampc_rti, duration_s: 300, mismatch.force_scale_rel: 0.1}
  - {controller: ampc_rti, duration_s: 300, mismatch.force_scale_rel: -0.1}
  - {controller: ampc_rti, duration_s: 300, noise.power_rel_sigma: 0.01}
  - {controller: ampc_rti, duration_s: 300, limits.yaw_rate_deg_s: 0.3}
