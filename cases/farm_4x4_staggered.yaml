# A staggered 4 x 4 farm: rows 5 D apart, 4 D within a row, every second row shifted by 2 D.
# Written as a grid farm and a margin domain (docs: the farm and domain descriptions); `wflab
# check-config cases/farm_4x4_staggered.yaml` prints the resolved grid, the cells of every rotor and the
# resolution warnings.
name: farm_4x4_staggered
domain: {margin_upstream_D: 3, margin_downstream_D: 8, margin_lateral_D: 3, cell_x_D: 0.4, cell_y_D: 0.5}
time: {dt_s: 1.0}
inflow: {u_ms: 8.0}
turbine: {diameter_m: 126.4, force_scale: 1.9, power_scale: 0.99}
solver: {linear_solver: gmres}
farm:
  grid: {rows: 4, columns: 4, spacing_x_D: 5, spacing_y_D: 4, stagger_y_D: 2}
