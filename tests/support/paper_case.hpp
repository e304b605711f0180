#pragma once
/// Test support: the benchmark case of spec/wfsim-model.md §6, built in code (independent of
/// the YAML loader, which has its own tests).
#include <vector>

#include "wflab/model/model_params.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::test_support {

inline model::ModelParams paper_params() {
  model::ModelParams p;  // the defaults are the paper's domain and constants
  p.turbines = {{404.8, 1158.4}, {402.4, 779.2}, {400.0, 400.0}, {1036.8, 1154.3}, {1034.4, 775.2},
                {1032.0, 396.0}, {1668.8, 1150.3}, {1666.3, 771.1}, {1663.9, 391.9}};
  return p;
}

inline solver::SolverOptions solver_options(solver::LinearSolverKind kind) {
  solver::SolverOptions o;
  o.linear_solver = kind;
  return o;
}

/// The paper's common initial state X_spin ([BENCH] §4.1): 6000 greedy steps from uniform flow
/// with the GMRES backend, made once per process (~2 s). `power`: the powers of the last step.
struct GreedySpinUp {
  GreedySpinUp()
      : model(paper_params(), solver_options(solver::LinearSolverKind::gmres)),
        state(model.initial_state()),
        greedy(model::TurbineCommands::uniform(9, 2.0, 0.0)) {
    for (int k = 0; k < 6000; ++k) power = model.step(state, greedy).power;
  }
  model::WindFarmModel model;
  model::FlowState state;
  model::TurbineCommands greedy;
  std::vector<double> power;
};

inline const GreedySpinUp& greedy_spin_up() {
  static const GreedySpinUp s;
  return s;
}

}  // namespace wflab::test_support
