# AMPC-RTI with the paper's settings ([BENCH] §4.1) and the spec's proposals (controllers.md §2, §7).
#   wflab run --case cases/paper_3x3.yaml --load-state SPINUP.ckp --controller ampc_rti \
#             --controller-config cases/controllers/ampc_rti.yaml --duration 1000 --out OUT
# Every key is shown with its default.
ampc_rti:
  horizon_steps: 200            # N_p (prediction horizon, steps of dt)
  control_horizon_steps: 200    # N_c <= N_p; inputs beyond N_c repeat the last
  receding_steps: 1             # N_r: inputs applied per optimisation
  step_rule: line_search        # line_search (the author's halving rule, §2.3) | fixed
  init_step_ct: 1.0             # delta_nu: first C'_T step, normalised by max |gradient|
  init_step_yaw_deg: 10.0       # delta_gamma: first yaw step [deg]
  max_trials: 20                # m_max of the line search
  dp_norm: 0.0                  # the author's no-change shortcut (relative); 0 = off
  adjoint_indexing: exact       # exact | author (the author's one-step index shift)
  convective_jacobian_at: next_state   # next_state (exact gradient) | same_state (WFSim's)
  fixed_step_ct: 0.05           # step_rule fixed: C'_T step
  fixed_step_yaw_deg: 0.5       # step_rule fixed: yaw step [deg]
  threads: 2                    # line-search trials evaluated concurrently (1 or 2)
  krylov_rel_tol: 1.0e-10       # prediction/adjoint GMRES tolerance; 0 = the case's (1e-13)
  reject_reversed_flow: true    # wflab safeguard: reject plans that reverse the flow through a rotor
