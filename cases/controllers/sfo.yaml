# SFO with the paper's settings ([BENCH] §4.1) and the spec's proposals (controllers.md §1, §7).
#   wflab run --case cases/paper_3x3.yaml --load-state SPINUP.ckp --controller sfo \
#             --controller-config cases/controllers/sfo.yaml --duration 10000 --out OUT
# Every key is shown with its default; --set step_yaw_deg=30 gives the fast run of §1.3.
sfo:
  p_ref_w: 18.0e6               # P_ref [W]
  mu: 2.8e-3                    # weight of ||C'_T||^2
  mu_yaw_per_deg2: 1.5e-5       # weight of ||yaw_deg||^2 [1/deg^2]
  step_ct: 0.3                  # alpha_nu
  step_yaw_deg: 10              # alpha_gamma of yaw_deg <- yaw_deg - alpha dJ/dyaw_deg [deg^2]
  plant_steps_per_update: 1     # one update every T plant steps
  relinearize_every: 1          # fresh S every M updates (multi-timescale SFO, §1.4)
  sensitivity_solve: adjoint    # adjoint (one transposed solve for S^T 1, all SFO needs) | forward (2N solves, S kept)
  output_jacobian: exact        # exact | simplified (the author's surrogate power)
  sensitivity: exact            # K of S: exact | wfsim_linear (WFSim's Linearversion terms, docs/optimum.md)
  adjoint_refactor_every: 10    # extension: with adjoint, factorize K every R calls, refine in between (1 with forward)
  thrust_weight: 0.0            # extension (issue 25): w_F of the thrust penalty w_F sum_i (F_i/F_ref)^2 in J; 0 = the paper's J
  thrust_ref_n: 1.0e6           # F_ref [N] of the thrust penalty
  yaw_rate_limit_deg_s: 0.0     # extension: SFO's own yaw drive, at most this rate [deg/s]; 0 = none
  yaw_dead_band_deg: 0.0        # extension: the drive starts only when SFO's yaw iterate is farther than this [deg]; 0 = none
