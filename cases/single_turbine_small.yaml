# One turbine on a small grid: the turbine-model unit case of spec/wfsim-model.md §7.4
# (dx = dy = 10 m, i_t = 5, rotor rows 5..8; both rotor-edge searches are exact ties).
# Parameters not named in §7.4 are the paper's (§6); with d_lower = 140 m the mixing-length
# ramp starts beyond this 140 m long domain, so there is no turbulent diffusion (l = 0).
name: single_turbine_small
domain: {length_x_m: 140.0, length_y_m: 120.0, nx: 15, ny: 13}
time: {dt_s: 1.0, start_uniform: true}
air: {density_kg_m3: 1.2}
inflow: {u_ms: 8.0, v_ms: 0.0, p_init_pa: 0.0}
turbine: {diameter_m: 30.0, force_scale: 1.9, power_scale: 0.99}
turbulence: {lm_slope: 0.05, d_lower_m: 140.0, d_upper_m: 1000.0}
solver: {linear_solver: gmres}
farm:
  turbines:
    - {x_m: 40.0, y_m: 60.0}
