// The adjoint gradient of the horizon power against central finite differences of re-simulated
// horizons (controllers.md §2.2), for C'_T and yaw, N_p = 1 and N_p > 1.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "wflab/model/horizon.hpp"
#include "../support/small_cases.hpp"

using namespace wflab;
using solver::LinearSolverKind;

namespace {

model::FlowState developed(const model::ModelParams& p) {
  model::WindFarmModel m(p, {});
  auto s = m.initial_state();
  for (int k = 0; k < 120; ++k) m.step(s, model::TurbineCommands::uniform(2, 2.0, 0.05));
  return s;
}

std::vector<model::TurbineCommands> random_sequence(std::size_t np, std::mt19937& rng) {
  std::uniform_real_distribution<double> ct(1.6, 2.2), yaw(-0.2, 0.3);
  std::vector<model::TurbineCommands> q(np);
  for (auto& c : q) c = {{ct(rng), ct(rng)}, {yaw(rng), yaw(rng)}};
  return q;
}

// ⟨∇𝒥, d⟩ against (𝒥(Q + εd) − 𝒥(Q − εd)) / 2ε, d random with unit-sized entries.
double relative_error(model::HorizonPredictor& h, const model::FlowState& x0, const std::vector<model::TurbineCommands>& q,
                      bool perturb_ct, bool perturb_yaw, std::mt19937& rng, const model::AdjointOptions& opts = {}) {
  h.simulate(x0, q, true);
  std::vector<Eigen::VectorXd> g;
  h.gradient(q, opts, g);
  std::normal_distribution<double> nd;
  const double eps_ct = 1e-4, eps_yaw = 1e-3 * M_PI / 180.0 * 10;
  auto qp = q, qm = q;
  double directional = 0;
  for (std::size_t j = 0; j < q.size(); ++j) {
    for (int t = 0; t < 2; ++t) {
      if (perturb_ct) {
        const double d = nd(rng);
        qp[j].ct_prime[t] += eps_ct * d;
        qm[j].ct_prime[t] -= eps_ct * d;
        directional += g[j][t] * eps_ct * d;
      }
      if (perturb_yaw) {
        const double d = nd(rng);
        qp[j].yaw[t] += eps_yaw * d;
        qm[j].yaw[t] -= eps_yaw * d;
        directional += g[j][2 + t] * eps_yaw * d;
      }
    }
  }
  const double fd = (h.simulate(x0, qp, false) - h.simulate(x0, qm, false)) / 2.0;
  return std::abs(fd - directional) / std::abs(fd);
}
}  // namespace

class HorizonGradient : public ::testing::TestWithParam<LinearSolverKind> {};

TEST_P(HorizonGradient, AdjointEqualsFiniteDifferencesForCtAndYaw) {
  const auto p = test_support::tiny_two_turbine_case();
  solver::SolverOptions o;
  o.linear_solver = GetParam();
  model::HorizonPredictor h(p, o);
  const auto x0 = developed(p);
  std::mt19937 rng(7);
  for (std::size_t np : {2u, 8u, 15u}) {
    const auto q = random_sequence(np, rng);
    EXPECT_LT(relative_error(h, x0, q, true, false, rng), 1e-6) << "C'_T, Np = " << np;
    EXPECT_LT(relative_error(h, x0, q, false, true, rng), 1e-6) << "yaw, Np = " << np;
    EXPECT_LT(relative_error(h, x0, q, true, true, rng), 1e-6) << "both, Np = " << np;
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, HorizonGradient, ::testing::Values(LinearSolverKind::klu, LinearSolverKind::gmres),
                         [](const auto& param_info) { return std::string(solver::to_string(param_info.param)); });

TEST_P(HorizonGradient, AdjointIncludesTheRelaxedFirstPredictionStep) {
  // controllers.md §2.3a item 4: every prediction's first step relaxed as WFSim's k = 1 step;
  // the gradient of that horizon against its own finite differences.
  const auto p = test_support::tiny_two_turbine_case();
  solver::SolverOptions o;
  o.linear_solver = GetParam();
  model::HorizonPredictor h(p, o);
  h.set_first_step_relaxation(true);
  const auto x0 = developed(p);
  std::mt19937 rng(5);
  for (std::size_t np : {2u, 10u}) {
    const auto q = random_sequence(np, rng);
    EXPECT_LT(relative_error(h, x0, q, true, true, rng), 1e-6) << "Np = " << np;
    EXPECT_LT(relative_error(h, x0, q, true, false, rng), 1e-6) << "C'_T, Np = " << np;
  }
  // The relaxation is there: q_0's gradient differs from the unrelaxed horizon's.
  const auto q = random_sequence(4, rng);
  std::vector<Eigen::VectorXd> g_relaxed, g_plain;
  h.simulate(x0, q, true);
  h.gradient(q, {}, g_relaxed);
  h.set_first_step_relaxation(false);
  h.simulate(x0, q, true);
  h.gradient(q, {}, g_plain);
  EXPECT_GT((g_relaxed[0] - g_plain[0]).norm(), 1e-3 * g_plain[0].norm());
}

TEST_P(HorizonGradient, AdjointIncludesATerminalReward) {
  // T(Q) = w sᵀ(q_{Np−1} − q_ref) (issue 10 item 4): the gradient of 𝒥 + T against central
  // differences of re-simulated horizons, with a slope of the size of the horizon gradient.
  const auto p = test_support::tiny_two_turbine_case();
  solver::SolverOptions o;
  o.linear_solver = GetParam();
  model::HorizonPredictor h(p, o);
  const auto x0 = developed(p);
  std::mt19937 rng(13);
  for (std::size_t np : {2u, 9u}) {
    const auto q = random_sequence(np, rng);
    h.simulate(x0, q, true);
    std::vector<Eigen::VectorXd> g;
    h.gradient(q, {}, g);
    Eigen::VectorXd slope(4);
    slope << 2.0 * g[0][0], -1.5 * g[0][1], 40.0 * g[0][2], -30.0 * g[0][3];
    h.set_terminal_reward(50.0, slope, random_sequence(1, rng)[0]);
    EXPECT_LT(relative_error(h, x0, q, true, true, rng), 1e-6) << "Np = " << np;
    EXPECT_LT(relative_error(h, x0, q, true, false, rng), 1e-6) << "C'_T, Np = " << np;
    // The reward is there: the last input's gradient moved by w s.
    std::vector<Eigen::VectorXd> gt;
    h.simulate(x0, q, true);
    h.gradient(q, {}, gt);
    EXPECT_LT((gt[np - 1] - g[np - 1] - 50.0 * slope).norm(), 1e-9 * (50.0 * slope).norm());
    h.clear_terminal_reward();
  }
}

TEST(HorizonGradient, OneStepHorizonReducesToDTransposeOnes) {
  const auto p = test_support::tiny_two_turbine_case();
  model::HorizonPredictor h(p, {});
  const auto x0 = developed(p);
  const std::vector<model::TurbineCommands> q = {{{1.9, 2.1}, {0.1, -0.2}}};
  h.simulate(x0, q, true);
  std::vector<Eigen::VectorXd> g;
  h.gradient(q, {}, g);
  model::WindFarmModel m(p, {});
  const auto out = m.outputs(x0, q[0]);
  for (int t = 0; t < 2; ++t) {
    EXPECT_NEAR(g[0][t], out.power[t] / q[0].ct_prime[t], 1e-9 * out.power[t]);  // D1 = P / C'_T
    EXPECT_NEAR(g[0][2 + t], -3.0 * std::tan(q[0].yaw[t]) * out.power[t], 1e-9 * out.power[t]);  // D2 per rad
  }
}

TEST(HorizonGradient, SameStateShortcutIsOnlyApproximate) {
  const auto p = test_support::tiny_two_turbine_case();
  model::HorizonPredictor h(p, {});
  const auto x0 = developed(p);
  std::mt19937 rng(11);
  const auto q = random_sequence(10, rng);
  model::AdjointOptions same;
  same.convective_jacobian_at_next_state = false;
  std::mt19937 r1(3), r2(3);
  const double exact = relative_error(h, x0, q, true, true, r1);
  const double approx = relative_error(h, x0, q, true, true, r2, same);
  model::AdjointOptions author;
  author.author_indexing = true;
  std::mt19937 r3(3);
  const double shifted = relative_error(h, x0, q, true, true, r3, author);
  std::printf("relative gradient error: exact %.2e, same_state %.2e, author indexing %.2e\n", exact, approx, shifted);
  EXPECT_LT(exact, 1e-6);
  EXPECT_GT(approx, 10 * exact);  // the spec measured 1e-5..7e-5 on its case
  EXPECT_GT(shifted, 1e-3);       // the spec measured 0.2-16 %
}
