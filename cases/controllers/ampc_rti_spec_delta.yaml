# AMPC-RTI with the spec's §2.3 proposal (controllers.md): separate step normalisations with
# delta_nu = 1, delta_gamma = 10 deg, no freeze, no C'_T rate limit, unrelaxed first steps (the
# ampc_rti defaults before issue 24). The bench's ampc_rti_spec_delta sensitivity row; on the paper
# case its plans drive a lateral cross-flow and the plant's flow diverges at 680 s (controllers.md
# §2.3a; docs/reproducing-the-paper.md). Every other key keeps its default (ampc_rti.yaml).
#   wflab run --case cases/paper_3x3.yaml --load-state SPINUP.ckp --controller ampc_rti \
#             --controller-config cases/controllers/ampc_rti_spec_delta.yaml --duration 1000 --out OUT
ampc_rti:
  step_normalisation: separate
  init_step_ct: 1.0
  init_step_yaw_deg: 10.0
  dp_norm: 0.0
  ct_rate_limit_per_step: 0.0
  prediction_first_step_relaxed: false
