# AMPC-RTI ([BENCH] §4.1 horizons) with the author's rule of controllers.md §2.3a: the configuration
# of `make bench`'s ampc_rti row (the AMPC study's choice, docs/reproducing-the-paper.md), so
#   wflab run --case cases/paper_3x3.yaml --load-state SPINUP.ckp --controller ampc_rti --duration 1000 --out OUT
# runs what the bench runs. Every key is shown with its default. The spec's §2.3 proposal (separate
# alphas, delta_nu = 1, delta_gamma = 10 deg; it diverges on the paper case) is the named
# configuration cases/controllers/ampc_rti_spec_delta.yaml (the bench's ampc_rti_spec_delta row).
ampc_rti:
  horizon_steps: 200            # N_p (prediction horizon, steps of dt)
  control_horizon_steps: 200    # N_c <= N_p; inputs beyond N_c repeat the last
  receding_steps: 1             # N_r: inputs applied per optimisation
  step_rule: line_search        # line_search (the author's halving rule, §2.3) | fixed
  init_step_ct: 4.0             # delta_nu: first C'_T step, normalised by max |gradient| (4 = the author's
                                #   alphai = 1/max|grad beta| in C'_T units)
  init_step_yaw_deg: 10.0       # delta_gamma: first yaw step [deg] (step_normalisation: separate only; the
                                #   spec's proposal, which diverges on the paper case; the author's unused alphai_phi is 1)
  max_trials: 20                # m_max of the line search
  dp_norm: 0.002                # the author's no-change shortcut (relative); 0 = off. [AMPC-code] AMPC.m:
                                #   dP = |P(i,1)/P(i-1,1) - 1| of consecutive base powers, dP_norm = 0.002
                                #   (WFAMPC_initialize.m); the line search runs only while dP > dP_norm
  freeze_rule: author           # what the shortcut does (controllers.md §2.3a item 2):
                                #   author = AMPC.m: skip the line search, apply q_0 (beta(:,1:Nr) =
                                #   beta(:,1)), set `constant = 1` so the next call does NOT shift the
                                #   sequence, alphai = alphai0;
                                #   shift = wflab's earlier rule: skip the search, alpha_0, shift as usual
  step_normalisation: shared    # separate = the paper's Eq. (13): alpha_nu = init_step_ct / max|g_nu|,
                                #   alpha_gamma = init_step_yaw_deg / max|g_gamma| (values: a spec proposal);
                                # shared = [AMPC-code] AMPC.m: alphai = 1/max|grad| of beta (= C'_T/4) only,
                                #   and update_Phi is called with the same alphai (alphai_phi is computed
                                #   and never used), so in C'_T units alpha_gamma = alpha_nu / 16 and the
                                #   author's rule is init_step_ct = 4; init_step_yaw_deg is then unused
  ct_rate_limit_per_step: 0.4   # |C'_T(j+1) - C'_T(j)| along every trial sequence, from the input applied
                                #   last; 0 = off. [AMPC-code] 469ea29 update_beta.m: |dbeta| <= dbeta_max =
                                #   0.1 (0.4 in C'_T) step by step from beta0, then betalim.m (clip to the
                                #   bounds, limit again). The author starts from the shifted plan's first
                                #   input; wflab from the applied one (controllers.md §2.3a item 3)
  prediction_first_step_relaxed: auto  # true: the first step of every prediction keeps 10 % of its
                                #   solve (WFSim's k = 1 relaxation, wfsim-model.md §5.2 item 5), as in
                                #   [AMPC-code] where every prediction is a fresh RunWFSim; the adjoint
                                #   includes it. Needs time.start_uniform: true and solver.max_it: 1;
                                #   auto = true on such a case (the paper's), false elsewhere
  adjoint_indexing: exact       # exact | author (the author's one-step index shift)
  convective_jacobian_at: next_state   # next_state (exact gradient) | same_state (WFSim's)
  terminal_weight: 0.0          # beyond the paper: w_T [steps], the steady operation the plan's last
                                #   input q_N stands for; 0 = no terminal cost
  terminal_cost: steady_power   # with terminal_weight > 0 (issue 24 item 1): steady_power = w_T P_ss(q_N),
                                #   the farm power of the steady state of holding q_N (Newton on the steady
                                #   equations, as wflab optimize), its exact gradient from the steady adjoint
                                #   (SFO's S^T 1 at that steady state); in the base's and every trial's value
                                #   (a trial whose steady solve fails is rejected);
                                # sfo_cost = -w_T P_ref J(q_N), SFO's regularised steady cost (weights below);
                                # first_order = issue 10's reward: w_T S^T 1 (q_N - q_ref) with S at the base
                                #   prediction's terminal state, q_ref its last input
  terminal_p_ref_w: 18.0e6      # sfo_cost: P_ref [W] (SFO's)
  terminal_mu: 2.8e-3           # sfo_cost: weight of ||C'_T||^2 (SFO's)
  terminal_mu_yaw_per_deg2: 1.5e-5  # sfo_cost: weight of ||yaw_deg||^2 [1/deg^2] (SFO's)
  initial_guess: held           # the first plan (issue 24 item 2): held = the inputs held before t = 0
                                #   ([BENCH] 4.1, greedy); given = the lists below (e.g. the
                                #   best ct, yaw_deg of wflab optimize's optimum.json); steady_optimum = a local
                                #   L-BFGS steady optimisation of the model (initial_guess_objective) from the
                                #   inputs applied at the first update, run in that update (its time: initial_guess_s)
  initial_guess_objective: power  # steady_optimum's objective: power (farm power) or sfo_cost (SFO's J)
                                #   (sfo_cost: with the terminal_p_ref_w, terminal_mu, terminal_mu_yaw weights)
  initial_guess_verify_steps: 0 # steady_optimum: reachability check [time steps]; 0 = none (reached or not)
                                #   N > 0: the best point of the optimiser's path that N steps from the steady
                                #   state of the applied inputs reach (docs/optimum.md); none: the held inputs
                                # initial_guess_ct_prime, initial_guess_yaw_deg: the given plan's C'_T and
                                #   yaw [deg], one per turbine (lists; no default, so not set here)
  shift_fill: last              # what each shift appends at the plan's end: last = the last input repeated
                                #   (2.4); initial_guess = the initial guess
  iterations_per_update: 1      # gradient steps (prediction, adjoint, line search) per sampling step; RTI = 1.
                                #   Later ones start from the accepted trial's trajectory and the last adjoint
  fixed_step_ct: 0.05           # step_rule fixed: C'_T step
  fixed_step_yaw_deg: 0.5       # step_rule fixed: yaw step [deg]
  threads: 2                    # line-search trials evaluated concurrently (1 or 2)
  krylov_rel_tol: 1.0e-10       # prediction/adjoint GMRES tolerance; 0 = the case's (1e-13)
  reject_reversed_flow: true    # wflab safeguard: reject plans that reverse the flow through a rotor
