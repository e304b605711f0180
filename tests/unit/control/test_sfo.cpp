// SFO (controllers.md §1): forward and adjoint sensitivities agree, the projection keeps the
// commands in the box, a degree configuration is the radian one to round-off (§0.2), the update
// and relinearisation rates, and every bad setting is refused naming key and value.
//
// Small case: 20 × 12 grid, three turbines (the case of tests/physics/test_linearization.cpp),
// spun up 150 steps with yawed inputs, so the flow is non-uniform and asymmetric.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "../../support/paper_case.hpp"
#include "../../support/small_cases.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/control/sfo.hpp"
#include "wflab/core/error.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/model/sensitivity.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;
using control::Sfo;
using control::SfoCoefficients;
using control::SfoConfig;
using model::TurbineCommands;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

model::ModelParams small_case() { return test_support::three_turbine_jacobian_case(); }

solver::SolverOptions klu() { return test_support::solver_options(solver::LinearSolverKind::klu); }

TurbineCommands spin_up_commands() { return {{2.0, 1.6, 1.2}, {10 * kDeg, -6 * kDeg, 0.0}}; }

// The small case after 150 steps, with the powers of the last step: the start of every loop.
struct Start {
  Start() : plant(small_case(), klu()), state(plant.initial_state()), applied(spin_up_commands()) {
    for (int k = 0; k < 150; ++k) power = plant.step(state, applied).power;
  }
  model::WindFarmModel plant;
  model::FlowState state;
  TurbineCommands applied;
  std::vector<double> power;
};

control::ControlSetup setup_for(const TurbineCommands& initial) {
  control::ControlSetup s;
  s.n_turbines = 3;
  s.initial_commands = initial;
  s.model_params = small_case();
  s.solver_options = klu();
  return s;
}

double rel_diff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

// The commands q_0, q_1, … of a harness run (controllers.md §0.1, perfect estimator), from the
// recorder's CT_i and yaw_i_deg columns: per row N C'_T then N yaw [rad].
std::vector<std::vector<double>> recorded_commands(const io::TimeseriesRecorder& rec, std::size_t n) {
  std::vector<std::vector<double>> out;
  for (std::size_t k = 0; k < rec.n_rows(); ++k) {
    const auto row = rec.row(k);
    std::vector<double> q(row.begin() + static_cast<long>(2 + 2 * n), row.begin() + static_cast<long>(2 + 4 * n));
    for (std::size_t i = n; i < 2 * n; ++i) q[i] *= kDeg;
    out.push_back(std::move(q));
  }
  return out;
}

// Runs `steps` closed-loop calls with the harness from a fresh Start; returns every command,
// flattened.
std::vector<double> trajectory(control::Controller& c, long steps, const TurbineCommands& initial) {
  Start s;
  const auto setup = setup_for(initial);
  c.reset(setup);
  harness::Estimator est("perfect");
  io::TimeseriesRecorder rec(3, harness::extra_columns(c));
  (void)harness::run_closed_loop(s.plant, s.state, c, est, setup, steps, rec);
  std::vector<double> out;
  for (const auto& q : recorded_commands(rec, 3)) out.insert(out.end(), q.begin(), q.end());
  return out;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

control::Settings settings(std::initializer_list<std::pair<std::string, std::string>> kv) {
  control::Settings s("sfo");
  for (const auto& [k, v] : kv) s.set(k, v);
  return s;
}
}  // namespace

TEST(SteadySensitivity, ForwardColumnSumsEqualTheAdjointToRoundOff) {
  Start s;
  for (auto output : {model::OutputJacobian::exact, model::OutputJacobian::simplified}) {
    model::SteadySensitivity sens(s.plant, output);
    sens.linearize(s.state, s.applied);
    const Eigen::MatrixXd forward = sens.forward();
    EXPECT_EQ(sens.linear_solves(), 6);
    const Eigen::VectorXd w = Eigen::Vector3d(1.0, -0.3, 2.5);
    const Eigen::VectorXd adjoint_w = sens.adjoint(w);
    EXPECT_LT(rel_diff(forward.transpose() * w, adjoint_w), 1e-10);
    const Eigen::VectorXd adjoint_1 = sens.adjoint(Eigen::Vector3d::Ones());
    EXPECT_LT(rel_diff(forward.colwise().sum().transpose(), adjoint_1), 1e-10) << control::to_string(output);
  }
}

TEST(SteadySensitivity, PivotsPreparedAtUniformFlowGiveTheSameSensitivity) {
  // prepare() fixes K's orderings and pivots from another point (SFO: uniform flow, at reset);
  // the first linearize() then factorizes its own K with them, and S is the same to round-off.
  Start s;
  model::SteadySensitivity plain(s.plant);
  plain.linearize(s.state, s.applied);
  const Eigen::MatrixXd expected = plain.forward();
  for (int r : {1, 10}) {
    model::AdjointRefinement refinement;
    refinement.refactor_every = r;
    model::SteadySensitivity prepared(s.plant, model::OutputJacobian::exact, refinement);
    prepared.prepare(s.plant.initial_state(), model::TurbineCommands::uniform(3, 2.0, 0.0));
    prepared.linearize(s.state, s.applied);
    EXPECT_TRUE(prepared.factorized()) << "the first linearize() factorizes its own K, R = " << r;
    EXPECT_LT(rel_diff(prepared.adjoint(Eigen::Vector3d::Ones()), expected.colwise().sum().transpose()), 1e-10) << r;
    EXPECT_LT(rel_diff(prepared.forward().reshaped(), expected.reshaped()), 1e-10) << r;
  }
}

TEST(SteadySensitivity, SimplifiedOutputJacobiansDifferentiateTheSurrogatePower) {
  // P̃_t = c_p ½ρA C'_T (ū_t cos γ_t)³ with ū_t the rotor mean of u (controllers.md §0.3).
  Start s;
  model::SteadySensitivity sens(s.plant, model::OutputJacobian::simplified);
  sens.linearize(s.state, s.applied);
  const auto& g = s.plant.grid();
  auto surrogate = [&](const Eigen::VectorXd& x, const TurbineCommands& q) {
    Eigen::VectorXd p(3);
    for (int t = 0; t < 3; ++t) {
      const auto& c = s.plant.rotors()[static_cast<std::size_t>(t)];
      double ubar = 0;
      for (int j = c.j_lo; j <= c.j_hi; ++j) ubar += x[g.u_unknown(c.column, j)] / c.count();
      const double ue = ubar * std::cos(q.yaw[static_cast<std::size_t>(t)]);
      const auto& a = s.plant.discretization().actuator(static_cast<std::size_t>(t));
      p[t] = a.power_scale * 0.5 * a.rho * a.area() * q.ct_prime[static_cast<std::size_t>(t)] * ue * ue * ue;
    }
    return p;
  };
  const double h = 1e-5;
  const Eigen::VectorXd dx = Eigen::VectorXd::Random(s.state.x.size());
  const Eigen::VectorXd fd_x = (surrogate(s.state.x + h * dx, s.applied) - surrogate(s.state.x - h * dx, s.applied)) / (2 * h);
  EXPECT_LT(rel_diff(fd_x, sens.output_state_jacobian() * dx), 1e-7);
  for (int col = 0; col < 6; ++col) {
    TurbineCommands up = s.applied, down = s.applied;
    auto& v_up = col < 3 ? up.ct_prime : up.yaw;
    auto& v_down = col < 3 ? down.ct_prime : down.yaw;
    v_up[static_cast<std::size_t>(col % 3)] += h;
    v_down[static_cast<std::size_t>(col % 3)] -= h;
    const Eigen::VectorXd fd_q = (surrogate(s.state.x, up) - surrogate(s.state.x, down)) / (2 * h);
    // (T3 is not yawed: its yaw column is 0, so compare against the size of D.)
    EXPECT_LT((fd_q - sens.output_input_jacobian().col(col)).norm(), 1e-7 * sens.output_input_jacobian().norm())
        << "column " << col;
  }
}

TEST(Sfo, ForwardAndAdjointModesGiveTheSameTrajectory) {
  SfoConfig c;
  c.step_yaw_deg = 300;  // large, so that the yaw moves visibly in 40 steps
  c.sensitivity_solve = control::SensitivitySolve::forward;
  c.adjoint_refactor_every = 1;
  Sfo forward(c);
  c.sensitivity_solve = control::SensitivitySolve::adjoint;
  Sfo adjoint(c);
  const auto a = trajectory(forward, 40, spin_up_commands());
  const auto b = trajectory(adjoint, 40, spin_up_commands());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-10 * std::max(1.0, std::abs(b[i])));
  EXPECT_GT(std::abs(b.back() - spin_up_commands().yaw.back()), 1e-4);
}

TEST(Sfo, ProjectionKeepsCommandsOnTheBoundWhenTheGradientPushesOut) {
  // C'_T at its lower bound with a large regulariser (pushes C'_T down) and yaw at +30° with
  // P_ref far below the power (J then asks for less power, i.e. more yaw): both stay exactly on
  // their bound, every step.
  SfoConfig c;
  c.mu = 1.0;
  c.p_ref_w = 1e3;
  c.mu_yaw_per_deg2 = 0.0;
  c.step_yaw_deg = 1e4;
  Sfo sfo(c);
  Start s;
  const control::Bounds b;
  s.applied = TurbineCommands::uniform(3, b.ct_min, b.yaw_max);
  const auto setup = setup_for(s.applied);
  sfo.reset(setup);
  control::Measurements m;
  m.power_w = s.power;
  m.applied = &s.applied;
  m.flow_estimate = &s.state;
  const TurbineCommands q = sfo.update(m);
  // The unprojected step (eq. 1.3 without Π) leaves the box for every C'_T and some yaws; those
  // land exactly on the bound.
  const Eigen::VectorXd g = sfo.sensitivity_sum();
  const auto& k = sfo.coefficients();
  const double p = s.power[0] + s.power[1] + s.power[2];
  const double cy = 2.0 * (p - k.p_ref_w) / (k.p_ref_w * k.p_ref_w);
  int yaws_out = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const double ct_free = b.ct_min - k.step_ct * (2 * k.mu * b.ct_min + cy * g[ii]);
    const double yaw_free = b.yaw_max - k.step_yaw * (2 * k.mu_yaw * b.yaw_max + cy * g[3 + ii]);
    EXPECT_LT(ct_free, b.ct_min);
    EXPECT_EQ(q.ct_prime[i], b.ct_min);
    if (yaw_free > b.yaw_max) {
      ++yaws_out;
      EXPECT_EQ(q.yaw[i], b.yaw_max);
    }
    EXPECT_LE(q.yaw[i], b.yaw_max);
    EXPECT_GE(q.yaw[i], b.yaw_min);
  }
  EXPECT_GE(yaws_out, 1);
  // In closed loop: never outside the box (the harness clips nothing), C'_T on its bound all along.
  sfo.reset(setup);
  harness::Estimator est("perfect");
  io::TimeseriesRecorder rec(3, harness::extra_columns(sfo));
  const auto r = harness::run_closed_loop(s.plant, s.state, sfo, est, setup, 30, rec);
  EXPECT_EQ(r.violations_ct, 0);
  EXPECT_EQ(r.violations_yaw, 0);
  for (const auto& cmd : recorded_commands(rec, 3)) {
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(cmd[i], b.ct_min);
      EXPECT_GE(cmd[3 + i], b.yaw_min - 1e-15);  // (yaw recorded in degrees, converted back)
      EXPECT_LE(cmd[3 + i], b.yaw_max + 1e-15);
    }
  }
}

TEST(Sfo, DegreeConfigurationEqualsTheRadianCoefficientsToRoundOff) {
  // controllers.md §0.2: μ_γ,rad = μ_γ (180/π)², α_γ,rad = α_γ (π/180)². The radian
  // coefficients are computed here independently (division instead of multiplication).
  SfoConfig deg;
  deg.step_yaw_deg = 200;
  deg.mu_yaw_per_deg2 = 4e-4;
  Sfo from_degrees(deg);
  SfoCoefficients rad;
  rad.p_ref_w = deg.p_ref_w;
  rad.mu = deg.mu;
  rad.step_ct = deg.step_ct;
  rad.mu_yaw = 4e-4 / (kDeg * kDeg);
  rad.step_yaw = 200 / (180.0 / std::numbers::pi) / (180.0 / std::numbers::pi);
  Sfo from_radians(rad);
  const auto a = trajectory(from_degrees, 300, spin_up_commands());
  const auto b = trajectory(from_radians, 300, spin_up_commands());
  ASSERT_EQ(a.size(), b.size());
  double max_rel = 0;
  for (std::size_t i = 0; i < a.size(); ++i) max_rel = std::max(max_rel, std::abs(a[i] - b[i]) / std::max(1e-3, std::abs(b[i])));
  EXPECT_LT(max_rel, 1e-9);
  // The yaw did move (so the test exercises the yaw coefficients).
  EXPECT_GT(std::abs(a[a.size() - 3] - spin_up_commands().yaw[0]), 1e-3);
  // And the config written out is the degree one.
  EXPECT_NEAR(from_radians.config_json()["step_yaw_deg"].get<double>(), 200.0, 1e-12);
  EXPECT_NEAR(from_radians.config_json()["mu_yaw_per_deg2"].get<double>(), 4e-4, 1e-18);
}

TEST(Sfo, UpdatesEveryTStepsAndRelinearizesEveryMUpdates) {
  SfoConfig c;
  c.plant_steps_per_update = 2;
  c.relinearize_every = 3;
  c.step_yaw_deg = 300;
  c.sensitivity_solve = control::SensitivitySolve::forward;  // 2N = 6 solves per refresh
  c.adjoint_refactor_every = 1;
  Sfo sfo(c);
  Start s;
  const auto setup = setup_for(s.applied);
  sfo.reset(setup);
  // The progress callback runs after every step, i.e. after the update of that step's command.
  std::vector<nlohmann::json> stats;
  std::vector<Eigen::VectorXd> sums;
  harness::Estimator est("perfect");
  io::TimeseriesRecorder rec(3, harness::extra_columns(sfo));
  (void)harness::run_closed_loop(s.plant, s.state, sfo, est, setup, 14, rec, [&](long, long, const auto&) {
    stats.push_back(sfo.stats());
    sums.push_back(sfo.sensitivity_sum());
  });
  const auto commands = recorded_commands(rec, 3);
  ASSERT_EQ(stats.size(), 14u);
  for (std::size_t k = 0; k < 14; ++k) {
    const bool update = k % 2 == 0;
    const bool relin = k % 6 == 0;
    EXPECT_EQ(stats[k]["updated"].get<bool>(), update) << k;
    EXPECT_EQ(stats[k]["relinearized"].get<bool>(), relin) << k;
    EXPECT_EQ(stats[k]["linear_solves"].get<int>(), relin ? 6 : 0) << k;
    if (!update) {
      EXPECT_EQ(commands[k], commands[k - 1]) << "held at call " << k;
    }
    EXPECT_EQ(sums[k], sums[k - k % 6]) << "S frozen between refreshes, call " << k;
  }
  EXPECT_NE(sums[0], sums[6]);
}

TEST(Sfo, SignalsAreTheCostThePowerAndTheLargestYaw) {
  SfoConfig c;
  Sfo sfo(c);
  Start s;
  sfo.reset(setup_for(s.applied));
  control::Measurements m;
  m.power_w = s.power;
  m.applied = &s.applied;
  m.flow_estimate = &s.state;
  const TurbineCommands q = sfo.update(m);
  ASSERT_EQ(sfo.signal_names(), (std::vector<std::string>{"sfo_J", "sfo_P_measured_W", "sfo_max_abs_yaw_deg"}));
  double sig[3];
  sfo.signals(sig);
  const double p = s.power[0] + s.power[1] + s.power[2];
  double j = std::pow((p - c.p_ref_w) / c.p_ref_w, 2);
  for (std::size_t i = 0; i < 3; ++i)
    j += c.mu * std::pow(s.applied.ct_prime[i], 2) + c.mu_yaw_per_deg2 * std::pow(s.applied.yaw[i] / kDeg, 2);
  EXPECT_NEAR(sig[0], j, 1e-14 * j);
  EXPECT_DOUBLE_EQ(sig[1], p);
  EXPECT_NEAR(sig[2], std::max({std::abs(q.yaw[0]), std::abs(q.yaw[1]), std::abs(q.yaw[2])}) / kDeg, 1e-12);
}

TEST(Sfo, RegistryBuildsItAndConfigJsonHasEveryField) {
  auto c = control::make_controller("sfo", settings({{"step_yaw_deg", "30"}, {"sensitivity_solve", "adjoint"},
                                                     {"output_jacobian", "simplified"}, {"relinearize_every", "10"}}));
  EXPECT_EQ(c->name(), "sfo");
  EXPECT_TRUE(c->needs_flow_estimate());
  const auto j = c->config_json();
  EXPECT_EQ(j.size(), 15u);
  EXPECT_EQ(j["thrust_weight"].get<double>(), 0.0);
  EXPECT_EQ(j["yaw_dead_band_deg"].get<double>(), 0.0);
  EXPECT_EQ(j["adjoint_refactor_every"].get<long>(), 10);  // the adjoint mode's default
  EXPECT_EQ(j["sensitivity"].get<std::string>(), "exact");
  EXPECT_EQ(j["p_ref_w"].get<double>(), 18e6);
  EXPECT_EQ(j["mu"].get<double>(), 2.8e-3);
  EXPECT_EQ(j["mu_yaw_per_deg2"].get<double>(), 1.5e-5);
  EXPECT_EQ(j["step_ct"].get<double>(), 0.3);
  EXPECT_EQ(j["step_yaw_deg"].get<double>(), 30.0);
  EXPECT_EQ(j["plant_steps_per_update"].get<long>(), 1);
  EXPECT_EQ(j["relinearize_every"].get<long>(), 10);
  EXPECT_EQ(j["sensitivity_solve"].get<std::string>(), "adjoint");
  EXPECT_EQ(j["output_jacobian"].get<std::string>(), "simplified");
}

TEST(Sfo, RefusesAnUnknownKeyNamingIt) {
  const std::string msg = message_of([] { (void)control::make_controller("sfo", settings({{"step_yaw", "3"}})); });
  EXPECT_NE(msg.find("sfo.step_yaw"), std::string::npos) << msg;
  EXPECT_NE(msg.find("step_yaw_deg"), std::string::npos) << "did you mean: " << msg;
}

TEST(Sfo, RefusesBadValuesNamingKeyAndValue) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"step_ct", "-0.1"},          {"step_yaw_deg", "-3"},       {"p_ref_w", "0"},
      {"mu", "-1e-3"},              {"mu_yaw_per_deg2", "-2e-5"}, {"plant_steps_per_update", "0"},
      {"relinearize_every", "-2"},  {"sensitivity_solve", "backward"}, {"output_jacobian", "approximate"},
      {"step_ct", "fast"},          {"relinearize_every", "2.5"}, {"adjoint_refactor_every", "0"}};
  for (const auto& [key, value] : bad) {
    const std::string msg = message_of([&] { (void)control::make_controller("sfo", settings({{key, value}})); });
    EXPECT_NE(msg.find("sfo." + key), std::string::npos) << msg;
    EXPECT_NE(msg.find(value), std::string::npos) << msg;
  }
  SfoConfig c;
  c.step_ct = -1;
  const std::string msg = message_of([&] { Sfo s(c); });
  EXPECT_NE(msg.find("sfo.step_ct"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-1"), std::string::npos) << msg;
}

TEST(Sfo, RefusesASetupWithTheWrongNumberOfTurbines) {
  Sfo sfo{SfoConfig{}};
  auto setup = setup_for(spin_up_commands());
  setup.n_turbines = 2;
  std::string msg = message_of([&] { sfo.reset(setup); });
  EXPECT_NE(msg.find("sfo.n_turbines = 2"), std::string::npos) << msg;
  setup = setup_for(TurbineCommands::uniform(4, 2.0, 0.0));
  msg = message_of([&] { sfo.reset(setup); });
  EXPECT_NE(msg.find("sfo.n_turbines"), std::string::npos) << msg;
  EXPECT_NE(msg.find("4 C'_T"), std::string::npos) << msg;
}

TEST(Sfo, TwoRunsOfTheSameCaseAreBitIdentical) {
  // The pivots of K are fixed by the first K of a run, so a rerun (and a fresh controller after
  // reset) repeats every command exactly.
  SfoConfig c;
  c.step_yaw_deg = 300;
  Sfo a(c);
  const auto first = trajectory(a, 30, spin_up_commands());
  const auto again = trajectory(a, 30, spin_up_commands());  // the same object after reset()
  Sfo b(c);
  const auto other = trajectory(b, 30, spin_up_commands());
  EXPECT_EQ(first, again);
  EXPECT_EQ(first, other);
}

TEST(Sfo, AdjointRefinementBetweenFactorizationsGivesTheDirectTrajectory) {
  // adjoint_refactor_every = 10: K factorized at calls 0, 10, 20, ...; in between Kᵀλ = Cᵀ1 by
  // refinement with the last factorization, warm-started, to a 1e-12 relative residual.
  SfoConfig c;
  c.step_yaw_deg = 300;
  c.sensitivity_solve = control::SensitivitySolve::adjoint;
  c.adjoint_refactor_every = 1;
  Sfo direct(c);
  c.adjoint_refactor_every = 10;
  Sfo refined(c);
  const auto a = trajectory(direct, 40, spin_up_commands());
  Start s;
  const auto setup = setup_for(spin_up_commands());
  refined.reset(setup);
  std::vector<nlohmann::json> stats;
  harness::Estimator est("perfect");
  io::TimeseriesRecorder rec(3, harness::extra_columns(refined));
  (void)harness::run_closed_loop(s.plant, s.state, refined, est, setup, 40, rec,
                                 [&](long, long, const auto&) { stats.push_back(refined.stats()); });
  std::vector<double> b;
  for (const auto& q : recorded_commands(rec, 3)) b.insert(b.end(), q.begin(), q.end());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-10 * std::max(1.0, std::abs(a[i])));
  for (std::size_t k = 0; k < stats.size(); ++k) {
    EXPECT_EQ(stats[k]["factorized"].get<bool>(), k % 10 == 0) << k;
    if (k % 10 != 0) {
      EXPECT_GE(stats[k]["linear_solves"].get<int>(), 1) << k;
    }
  }
  const std::string msg = message_of([] {
    (void)control::make_controller("sfo", settings({{"sensitivity_solve", "forward"}, {"adjoint_refactor_every", "5"}}));
  });
  EXPECT_NE(msg.find("sfo.adjoint_refactor_every = 5"), std::string::npos) << msg;
  // The default R = 10 is the adjoint mode's: forward alone takes R = 1 (it factorizes every K).
  const auto fwd = control::make_controller("sfo", settings({{"sensitivity_solve", "forward"}}))->config_json();
  EXPECT_EQ(fwd["adjoint_refactor_every"].get<long>(), 1);
  EXPECT_EQ(control::make_controller("sfo", settings({}))->config_json()["sensitivity_solve"].get<std::string>(), "adjoint");
}

// ---------------------------------------------------------------------------------------------
// Loads and actuator activity (issue 25): the thrust penalty and the yaw drive inside SFO.

// Weight 0 (whatever F_ref) and no yaw drive is the paper's SFO, command for command; a positive
// weight changes the trajectory (so the comparison can fail).
TEST(Sfo, ThrustWeightZeroAndNoYawDriveIsTodaysSfoBitForBit) {
  SfoConfig today;
  today.step_yaw_deg = 300;
  Sfo a(today);
  SfoConfig off = today;
  off.thrust_weight = 0.0;
  off.thrust_ref_n = 3.7e5;
  off.yaw_actuator = {0.0, 0.0};
  Sfo b(off);
  const auto ta = trajectory(a, 30, spin_up_commands());
  EXPECT_EQ(ta, trajectory(b, 30, spin_up_commands()));
  SfoConfig on = today;
  on.thrust_weight = 0.05;
  Sfo c(on);
  EXPECT_NE(ta, trajectory(c, 30, spin_up_commands()));
}

// One update with the penalty: ν_k = Π(ν − α_ν(2μν + c (Sᵀ1)_ν + (S_Fᵀ g)_ν)), g = 2 w F / F_ref²,
// with S and S_F from a SteadySensitivity of the test's own and F from the model's outputs; the
// forward and adjoint modes agree.
TEST(Sfo, ThrustPenaltyStepIsTheProjectedGradientOfThePenalisedCost) {
  Start s;
  for (auto mode : {control::SensitivitySolve::adjoint, control::SensitivitySolve::forward}) {
    SfoConfig cfg;
    cfg.thrust_weight = 0.02;
    cfg.thrust_ref_n = 2e5;
    cfg.step_yaw_deg = 300;
    cfg.sensitivity_solve = mode;
    cfg.adjoint_refactor_every = 1;
    Sfo sfo(cfg);
    sfo.reset(setup_for(s.applied));
    control::Measurements m;
    m.k = 0;
    m.t_s = s.state.time_s;
    m.power_w = s.power;
    m.applied = &s.applied;
    m.flow_estimate = &s.state;
    const TurbineCommands q = sfo.update(m);

    model::SteadySensitivity sens(s.plant);
    sens.linearize(s.state, s.applied);
    const Eigen::MatrixXd S = sens.forward();
    sens.linearize_thrust(s.state, s.applied);
    const Eigen::MatrixXd SF = sens.thrust_forward();
    const auto f = s.plant.outputs(s.state, s.applied).thrust;
    Eigen::Vector3d g;
    for (int i = 0; i < 3; ++i) g[i] = 2 * cfg.thrust_weight * f[static_cast<std::size_t>(i)] / (cfg.thrust_ref_n * cfg.thrust_ref_n);
    double p = 0;
    for (double x : s.power) p += x;
    const double c = 2 * (p - cfg.p_ref_w) / (cfg.p_ref_w * cfg.p_ref_w);
    const Eigen::VectorXd grad = c * S.colwise().sum().transpose() + SF.transpose() * g;
    const auto coef = SfoCoefficients::from_config(cfg);
    const control::Bounds b;
    for (int i = 0; i < 3; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const double nu = s.applied.ct_prime[ii], ga = s.applied.yaw[ii];
      const double nu_k = std::clamp(nu - coef.step_ct * (2 * coef.mu * nu + grad[i]), b.ct_min, b.ct_max);
      const double ga_k = std::clamp(ga - coef.step_yaw * (2 * coef.mu_yaw * ga + grad[3 + i]), b.yaw_min, b.yaw_max);
      EXPECT_NEAR(q.ct_prime[ii], nu_k, 1e-12) << control::to_string(mode) << " T" << i + 1;
      EXPECT_NEAR(q.yaw[ii], ga_k, 1e-12) << control::to_string(mode) << " T" << i + 1;
    }
    // The penalty pulls C'_T down: the C'_T entries of S_Fᵀ g are positive (more C'_T, more thrust).
    for (int i = 0; i < 3; ++i) EXPECT_GT((SF.transpose() * g)[i], 0.0);
  }
}

TEST(Sfo, YawDriveLimitsTheRateAndHoldsInsideTheDeadBand) {
  SfoConfig cfg;
  cfg.step_yaw_deg = 3000;  // SFO alone would move the yaw by far more than 0.05 deg a step
  Sfo free_sfo(cfg);
  const auto free_t = trajectory(free_sfo, 40, spin_up_commands());
  cfg.yaw_actuator.rate_limit_deg_s = 0.05;
  Sfo limited(cfg);
  const auto lim = trajectory(limited, 40, spin_up_commands());
  double max_free = 0, max_lim = 0;
  std::vector<double> prev(spin_up_commands().yaw);
  std::vector<double> prev_free(prev);
  for (std::size_t k = 0; k < 40; ++k)
    for (std::size_t i = 0; i < 3; ++i) {
      max_lim = std::max(max_lim, std::abs(lim[6 * k + 3 + i] - prev[i]));
      max_free = std::max(max_free, std::abs(free_t[6 * k + 3 + i] - prev_free[i]));
      prev[i] = lim[6 * k + 3 + i];
      prev_free[i] = free_t[6 * k + 3 + i];
    }
  EXPECT_GT(max_free, 0.2 * kDeg);
  EXPECT_LE(max_lim, 0.05 * kDeg * (1 + 1e-12));
  EXPECT_GT(max_lim, 0.04 * kDeg);
  // A dead band wider than the free run's whole excursion: the yaw never leaves the initial value.
  double excursion = 0;
  for (std::size_t k = 0; k < 40; ++k)
    for (std::size_t i = 0; i < 3; ++i) excursion = std::max(excursion, std::abs(free_t[6 * k + 3 + i] - spin_up_commands().yaw[i]));
  cfg.yaw_actuator = {0.0, 1.5 * excursion / kDeg};
  Sfo banded(cfg);
  const auto band = trajectory(banded, 40, spin_up_commands());
  for (std::size_t k = 0; k < 40; ++k)
    for (std::size_t i = 0; i < 3; ++i)
      EXPECT_NEAR(band[6 * k + 3 + i], spin_up_commands().yaw[i], 1e-15) << k;  // held (recorded in deg, read back)
  EXPECT_GT(excursion, 1e-3 * kDeg);  // the free run did move
}

TEST(Sfo, RefusesBadLoadSettingsNamingKeyAndValue) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"thrust_weight", "-1"}, {"thrust_ref_n", "0"}, {"yaw_rate_limit_deg_s", "-0.3"}, {"yaw_dead_band_deg", "-2"}};
  for (const auto& [key, value] : bad) {
    const std::string msg = message_of([&] { (void)control::make_controller("sfo", settings({{key, value}})); });
    EXPECT_NE(msg.find("sfo." + key), std::string::npos) << msg;
    EXPECT_NE(msg.find(value), std::string::npos) << msg;
  }
  const std::string msg =
      message_of([] { (void)control::make_controller("sfo", settings({{"thrust_weight", "0.1"}, {"relinearize_every", "5"}})); });
  EXPECT_NE(msg.find("sfo.thrust_weight = 0.1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("relinearize_every = 1"), std::string::npos) << msg;
}
