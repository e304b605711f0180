# The paper's domain and flow (spec/wfsim-model.md §6) without turbines: the free stream must
# stay uniform (a physics check). turbine.diameter_m is required but unused here.
name: no_turbines
domain: {length_x_m: 2518.8, length_y_m: 1558.4, nx: 50, ny: 25}
inflow: {u_ms: 8.0, v_ms: 0.0}
turbine: {diameter_m: 126.4}
solver: {linear_solver: gmres}
farm:
  turbines: []
