# A 5 x 5 farm on the paper's spacing (5 D x 3 D) and about its resolution.
# Written as a grid farm and a margin domain (docs: the farm and domain descriptions); `wflab
# check-config cases/farm_5x5.yaml` prints the resolved grid, the cells of every rotor and the
# resolution warnings.
name: farm_5x5
domain: {margin_upstream_D: 3, margin_downstream_D: 8, margin_lateral_D: 3, cell_x_D: 0.4, cell_y_D: 0.5}
time: {dt_s: 1.0}
inflow: {u_ms: 8.0}
turbine: {diameter_m: 126.4, force_scale: 1.9, power_scale: 0.99}
solver: {linear_solver: gmres}
farm:
  grid: {rows: 5, columns: 5, spacing_x_D: 5, spacing_y_D: 3}
