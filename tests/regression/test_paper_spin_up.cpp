// Spec §7.2 (the full 6000 s spin-up and the greedy fields) and §7.3 (T2 at +20 deg).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/paper_case.hpp"
#include "../support/spec_tables.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;
using test_support::expect_row;
using test_support::kRelTol;
using test_support::spec_table;

// The whole table and the greedy steady state of §7.2 (6000 steps, fast path).
TEST(PaperGreedyLong, SpinUpMatchesSpecTableAndFields) {
  model::WindFarmModel m(test_support::paper_params(),
                         test_support::solver_options(solver::LinearSolverKind::gmres));
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(9, 2.0, 0.0);
  for (long k = 1; k <= 6000; ++k) {
    const auto out = m.step(s, cmd);
    if (spec_table().count(k)) expect_row(k, out);
  }
  const auto& g = m.grid();
  auto u = [&](int i, int j) { return s.u[g.field(i, j)]; };
  // Rotor-averaged u at t = 6000 s, printed to 4 decimals.
  const auto out = m.outputs(s, cmd);
  const double rotor_u[9] = {5.1331, 5.3082, 5.1331, 2.5918, 2.0318, 2.5951, 2.0900, 1.6244, 2.1143};
  for (int t = 0; t < 9; ++t) EXPECT_NEAR(out.rotor_u[t], rotor_u[t], 6e-5) << "T" << t + 1;
  EXPECT_NEAR(u(30, 13), 0.467, 6e-4);
  EXPECT_NEAR(u(3, 13), 7.969, 6e-4);
  EXPECT_NEAR(u(49, 13), 3.152, 6e-4);
  EXPECT_NEAR(u(50, 13), 3.152, 6e-4);
  const double profile[11] = {4.878, 8.670, 8.726, 7.945, 2.872, 2.567, 2.872, 7.946, 8.726, 8.670, 4.868};
  for (int j = 8; j <= 18; ++j) EXPECT_NEAR(u(18, j), profile[j - 8], 6e-4) << "u[18][" << j << "]";
  double umin = 1e9, umax = -1e9, pmin = 1e9, pmax = -1e9;
  for (double x : s.u) umin = std::min(umin, x), umax = std::max(umax, x);
  for (double x : s.p) pmin = std::min(pmin, x), pmax = std::max(pmax, x);
  EXPECT_NEAR(umin, 0.099, 6e-4);
  EXPECT_NEAR(umax, 9.325, 6e-4);
  EXPECT_NEAR(pmin, -19.6, 0.06);
  EXPECT_NEAR(pmax, 31.5, 0.06);
}

// §7.3: T2 at +20 degrees, 1500 steps from uniform flow.
TEST(PaperGreedyLong, YawedT2MatchesSpecSection73) {
  model::WindFarmModel m(test_support::paper_params(),
                         test_support::solver_options(solver::LinearSolverKind::gmres));
  auto s = m.initial_state();
  auto cmd = model::TurbineCommands::uniform(9, 2.0, 0.0);
  cmd.yaw[1] = 20.0 * M_PI / 180.0;
  model::TurbineOutputs out;
  for (long k = 1; k <= 1500; ++k) out = m.step(s, cmd);
  const double p[9] = {1.96189e6, 2.23417e6, 2.20819e6, 7.08234e5, 3.76515e5,
                       1.17814e5, 4.97286e5, 2.97881e5, 2.70841e5};
  for (int t = 0; t < 9; ++t) EXPECT_NEAR(out.power[t], p[t], kRelTol * p[t]) << "T" << t + 1;
  EXPECT_NEAR(out.total_power(), 8.672822e6, kRelTol * 8.672822e6);
  const auto& g = m.grid();
  const double u18[11] = {2.685, 7.739, 8.634, 8.499, 4.449, 3.388, 4.295, 6.958, 8.178, 8.432, 6.143};
  for (int j = 8; j <= 18; ++j) EXPECT_NEAR(s.u[g.field(18, j)], u18[j - 8], 6e-4) << "u[18][" << j << "]";
  const double v12[7] = {0.488, 0.638, 0.825, 0.960, 1.111, 1.061, 1.107};
  for (int j = 10; j <= 16; ++j) EXPECT_NEAR(s.v[g.field(12, j)], v12[j - 10], 6e-4) << "v[12][" << j << "]";
}
