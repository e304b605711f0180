# The power-DEL trade-off of SFO's thrust penalty (issue 25, docs/controllers.md): SFO on the
# paper case with w_F Σ_i (F_i / 1 MN)² added to its steady cost, w_F from 0 (the paper's SFO) up;
# each row's farm DEL of the tower-base moment proxy against its greedy baseline's is in
# results.md (columns "farm DEL moment" and "vs greedy"). 6 scenarios of the paper's SFO run
# length after one shared 6000 s greedy spin-up.
#   wflab sweep cases/sweeps/sfo_thrust_penalty_paper.yaml --out out/sfo_thrust_penalty --jobs 2
name: sfo_thrust_penalty_paper
description: SFO with a thrust penalty of weight w_F in its steady cost, paper case (power against DEL)
base_case: ../paper_3x3.yaml
spinup_s: 6000
duration_s: 10000
fixed: {controller: sfo, settings.thrust_ref_n: 1.0e6}
dimensions:
  settings.thrust_weight: [0, 0.001, 0.003, 0.01, 0.03, 0.1]
