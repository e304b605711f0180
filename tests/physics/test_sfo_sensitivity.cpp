// The SFO sensitivity S = C K⁻¹ B + D (controllers.md eq. 1.2) at a converged steady state is
// the derivative of the steady input→power map h(q): checked against brute force (perturb one
// input, run the plant to its new steady state, difference the total powers; controllers.md §0.3
// "Checking S against brute force"). Totals Σ_i S_ij are compared, as the spec advises.
//
// Case: 30 × 16 grid (dx = dy = 100 m), three turbines with a partial wake overlap, C'_T and
// yaw different for each, so the flow is asymmetric and away from the symmetric kinks of the
// greedy flow.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "wflab/model/sensitivity.hpp"
#include "../support/paper_case.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;
using model::TurbineCommands;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

model::ModelParams case_params() {
  model::ModelParams p;
  p.length_x = 2900;
  p.length_y = 1500;
  p.nx = 30;
  p.ny = 16;
  p.rotor_diameter = 250;
  p.turbines = {{500, 760}, {1300, 860}, {1300, 400}};
  // The steady state does not depend on the time step (the time term cancels in F_ss); a longer
  // step only gets there in fewer steps.
  p.dt = 5.0;
  return p;
}

solver::SolverOptions klu() { return test_support::solver_options(solver::LinearSolverKind::klu); }

const TurbineCommands& base_commands() {
  static const TurbineCommands q{{2.0, 1.7, 1.4}, {8 * kDeg, -5 * kDeg, 3 * kDeg}};
  return q;
}

// Steps until the u, v unknowns change by less than tol [m/s] in one step (the steady state of
// the time stepping is the zero of F_ss, controllers.md eq. 0.2).
long run_to_steady(model::WindFarmModel& m, model::FlowState& s, const TurbineCommands& q, double tol, long max_steps) {
  const int nuv = m.grid().nu() + m.grid().nv();
  Eigen::VectorXd prev = s.x.head(nuv);
  for (long k = 1; k <= max_steps; ++k) {
    m.step(s, q);
    const double change = (s.x.head(nuv) - prev).cwiseAbs().maxCoeff();
    if (change < tol) return k;
    prev = s.x.head(nuv);
  }
  return -1;
}

struct Steady {
  Steady() : model(case_params(), klu()), state(model.initial_state()) {
    steps = run_to_steady(model, state, base_commands(), 1e-12, 40000);
  }
  model::WindFarmModel model;
  model::FlowState state;
  long steps;
};
const Steady& steady() {
  static const Steady s;
  return s;
}

double total_steady_power(const TurbineCommands& q) {
  const Steady& base = steady();
  model::WindFarmModel m(case_params(), klu());
  model::FlowState s = base.state;
  EXPECT_GT(run_to_steady(m, s, q, 1e-12, 40000), 0) << "not steady";
  return m.outputs(s, q).total_power();
}
}  // namespace

TEST(SfoSensitivityLong, TotalsEqualBruteForceSteadyStateDifferences) {
  const Steady& base = steady();
  ASSERT_GT(base.steps, 0) << "the base case did not reach a steady state";
  model::SteadySensitivity sens(base.model);
  sens.linearize(base.state, base_commands());
  const Eigen::VectorXd totals = sens.forward().colwise().sum().transpose();
  const Eigen::VectorXd adjoint = sens.adjoint(Eigen::Vector3d::Ones());
  EXPECT_LT((totals - adjoint).norm(), 1e-10 * adjoint.norm());

  // Central differences with the spec's perturbation sizes: 0.005 in C'_T, 0.1° in yaw.
  const int n = 3;
  for (int j = 0; j < 2 * n; ++j) {
    const double h = j < n ? 0.005 : 0.1 * kDeg;
    TurbineCommands up = base_commands(), down = base_commands();
    auto& v_up = j < n ? up.ct_prime : up.yaw;
    auto& v_down = j < n ? down.ct_prime : down.yaw;
    v_up[static_cast<std::size_t>(j % n)] += h;
    v_down[static_cast<std::size_t>(j % n)] -= h;
    const double fd = (total_steady_power(up) - total_steady_power(down)) / (2 * h);
    std::printf("steps to steady state of the base: %ld\n", base.steps);
    // Scale of the input's group (C'_T columns in W, yaw columns in W/rad), so a total near 0
    // is compared with the size of its neighbours.
    const double scale = std::max(std::abs(totals[j]), 0.1 * (j < n ? totals.head(n) : totals.tail(n)).cwiseAbs().maxCoeff());
    EXPECT_LT(std::abs(fd - totals[j]), 1e-3 * scale)
        << (j < n ? "C'_T" : "yaw") << " of T" << j % n + 1 << ": brute force " << fd << ", S " << totals[j];
    std::printf("input %d (%s of T%d): brute force %.6e, S %.6e, rel diff %.2e\n", j, j < n ? "C'_T" : "yaw", j % n + 1,
                fd, totals[j], std::abs(fd - totals[j]) / std::abs(totals[j]));
  }
}
