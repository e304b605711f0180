# DIAGNOSTIC (not the paper's case): the paper's 3x3 farm with 10 more cells (649 m) on each
# lateral side (ny 25 -> 45, same cell size), turbines shifted by the same, to see whether the
# lateral boundaries matter. Greedy after 6000 s: 8.9695 MW (paper domain: 7.6853 MW).
# The paper's 3x3 benchmark (spec/wfsim-model.md §6): WFSim's
# layoutDefinitions/layoutSet_sowfa_9turb_apc_alm_turbl.m with the paper's overrides
# Nx = 50, Ny = 25 (file: 100 x 42) and u_Inf = 8.0 m/s (file: 12.0214); solver settings of
# solverSet_default. Turbine coordinates are the layout file's T1..T9, in that order.
# The krylov_* keys are wflab's GMRES settings (not part of WFSim).
name: paper_3x3_wide
domain: {length_x_m: 2518.8, length_y_m: 2857.0667, nx: 50, ny: 45}
time: {dt_s: 1.0, start_uniform: true}
air: {density_kg_m3: 1.2}
inflow: {u_ms: 8.0, v_ms: 0.0, p_init_pa: 0.0}
turbine: {diameter_m: 126.4, force_scale: 1.9, power_scale: 0.99}
turbulence: {lm_slope: 0.05, d_lower_m: 140.0, d_upper_m: 1000.0}
solver: {linear_solver: gmres, max_it: 1, max_it_steady: 50, max_it_dyn: 1, conv_eps: 1.0e-6,
         krylov_rel_tol: 1.0e-13, krylov_max_iter: 300, krylov_restart: 60}
farm:
  turbines:                       # grid cells (spec §6): column i_t, rotor rows R_t
    - {x_m: 404.8, y_m: 1807.7333}   # T1: 9, 28..30
    - {x_m: 402.4, y_m: 1428.5333}    # T2: 9, 22..24
    - {x_m: 400.0, y_m: 1049.3333}    # T3: 9, 16..18
    - {x_m: 1036.8, y_m: 1803.6333}  # T4: 21, 28..30
    - {x_m: 1034.4, y_m: 1424.5333}   # T5: 21, 22..24
    - {x_m: 1032.0, y_m: 1045.3333}   # T6: 21, 16..18
    - {x_m: 1668.8, y_m: 1799.6333}  # T7: 33, 28..30
    - {x_m: 1666.3, y_m: 1420.4333}   # T8: 33, 22..24
    - {x_m: 1663.9, y_m: 1041.2333}   # T9: 33, 16..18
