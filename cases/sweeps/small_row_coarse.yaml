# cases/sweeps/small_row.yaml on a coarser grid (20 x 11 instead of 30 x 16): a controller's own
# model for the grid-resolution mismatch of cases/sweeps/model_grid_small.yaml.
name: small_row_coarse
domain: {length_x_m: 1500, length_y_m: 800, nx: 20, ny: 11}
time: {dt_s: 1.0}
inflow: {u_ms: 8.0}
turbine: {diameter_m: 100}
solver: {linear_solver: gmres}
farm:
  turbines:
    - {x_m: 300, y_m: 420}
    - {x_m: 800, y_m: 380}
