# A small two-turbine row for quick sweeps (cases/sweeps/*.yaml): 30 x 16 cells.
name: small_row
domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}
time: {dt_s: 1.0}
inflow: {u_ms: 8.0}
turbine: {diameter_m: 100}
solver: {linear_solver: gmres}
farm:
  turbines:
    - {x_m: 300, y_m: 420}
    - {x_m: 800, y_m: 380}
