// Spec §7.2, steps 1..100 from uniform flow, with each linear-solver backend.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/paper_case.hpp"
#include "../support/spec_tables.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/linear_solver.hpp"

using namespace wflab;
using test_support::expect_row;
using test_support::spec_table;

class PaperGreedy : public ::testing::TestWithParam<solver::LinearSolverKind> {};

TEST_P(PaperGreedy, EarlyStepsMatchSpecTable) {
  model::WindFarmModel m(test_support::paper_params(), test_support::solver_options(GetParam()));
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(9, 2.0, 0.0);
  for (long k = 1; k <= 100; ++k) {
    const auto out = m.step(s, cmd);
    if (spec_table().count(k)) expect_row(k, out);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, PaperGreedy,
                         ::testing::Values(solver::LinearSolverKind::klu, solver::LinearSolverKind::eigen_lu,
                                           solver::LinearSolverKind::gmres),
                         [](const auto& param_info) {
                           return std::string(solver::to_string(param_info.param));
                         });

