# A 10 x 10 farm on the paper's spacing (5 D x 3 D), 4 cells across a rotor, 3 D margins (the scaling issue's target case).
# Written as a grid farm and a margin domain (docs: the farm and domain descriptions); `wflab
# check-config cases/farm_10x10.yaml` prints the resolved grid, the cells of every rotor and the
# resolution warnings.
name: farm_10x10
domain: {margin_upstream_D: 3, margin_downstream_D: 3, margin_lateral_D: 3, cell_x_D: 0.5, cell_y_D: 0.25}
time: {dt_s: 1.0}
inflow: {u_ms: 8.0}
turbine: {diameter_m: 126.4, force_scale: 1.9, power_scale: 0.99}
solver: {linear_solver: gmres}
farm:
  grid: {rows: 10, columns: 10, spacing_x_D: 5, spacing_y_D: 3}
