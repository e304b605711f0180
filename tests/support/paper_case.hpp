#pragma once
/// Test support: the benchmark case of spec/wfsim-model.md §6, built in code (independent of
/// the YAML loader, which has its own tests).
#include "wflab/model/model_params.hpp"

namespace wflab::test_support {

inline model::ModelParams paper_params() {
  model::ModelParams p;  // the defaults are the paper's domain and constants
  p.turbines = {{404.8, 1158.4}, {402.4, 779.2}, {400.0, 400.0}, {1036.8, 1154.3}, {1034.4, 775.2},
                {1032.0, 396.0}, {1668.8, 1150.3}, {1666.3, 771.1}, {1663.9, 391.9}};
  return p;
}

inline model::SolverOptions solver_options(model::LinearSolverKind kind) {
  model::SolverOptions o;
  o.linear_solver = kind;
  return o;
}

}  // namespace wflab::test_support
