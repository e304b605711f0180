// AMPC-RTI (controllers.md §2): shift-and-repeat, line-search acceptance, bounds, the rise of
// the power from a greedy steady state within the horizon, strict configuration.
#include <gtest/gtest.h>

#include <cmath>

#include "wflab/control/ampc_rti.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/io/controller_config.hpp"
#include "wflab/model/sensitivity.hpp"
#include "wflab/optim/steady_optimizer.hpp"
#include "../../support/control_setup.hpp"
#include "../../support/recorded_loop.hpp"
#include "../../support/small_cases.hpp"

using namespace wflab;

namespace {

control::ControlSetup setup_for(const model::ModelParams& p) { return test_support::greedy_setup_for(p); }

// The tiny case's greedy steady state.
model::FlowState tiny_greedy_state(model::WindFarmModel& plant, int steps = 300) { return test_support::greedy_state(plant, steps); }

// Bounds up to C'_T = 10 and a kept plan of C'_T = 10: it reverses the flow, then breaks down.
control::ControlSetup setup_with_ct10_plan(const model::ModelParams& p) {
  auto setup = setup_for(p);
  setup.bounds.ct_max = 10.0;
  setup.initial_commands = model::TurbineCommands::uniform(2, 10.0, 0.0);
  return setup;
}

// What the harness gives the controller: last outputs, the applied inputs, the state.
control::Measurements measurements(const model::TurbineOutputs& out, const model::TurbineCommands& applied,
                                   const model::FlowState& state) {
  control::Measurements m;
  m.power_w = out.power;
  m.applied = &applied;
  m.flow_estimate = &state;
  return m;
}

// The spec's §2.3 proposal (cases/controllers/ampc_rti_spec_delta.yaml; the defaults before issue
// 24): the setting these tests were written for, so that a line search runs at every call.
const std::vector<std::pair<std::string, std::string>> kSpecDelta = {
    {"step_normalisation", "separate"}, {"init_step_ct", "1"},  {"init_step_yaw_deg", "10"},
    {"dp_norm", "0"},                   {"ct_rate_limit_per_step", "0"}, {"prediction_first_step_relaxed", "false"}};

// AMPC-RTI with the spec's proposal and then `kv` (later keys win).
std::unique_ptr<control::Controller> ampc(std::vector<std::pair<std::string, std::string>> kv) {
  control::Settings s("ampc_rti");
  for (auto& [k, v] : kSpecDelta) s.set(k, v);
  for (auto& [k, v] : kv) s.set(k, v);
  return control::make_controller("ampc_rti", s);
}
// AMPC-RTI with the controller's own defaults and then `kv`.
std::unique_ptr<control::Controller> ampc_defaults(std::vector<std::pair<std::string, std::string>> kv) {
  control::Settings s("ampc_rti");
  for (auto& [k, v] : kv) s.set(k, v);
  return control::make_controller("ampc_rti", s);
}
}  // namespace

TEST(AmpcRti, ShiftDropsTheFirstInputsAndRepeatsTheLast) {
  std::vector<model::TurbineCommands> seq;
  for (int j = 0; j < 5; ++j) seq.push_back(model::TurbineCommands::uniform(1, 1.0 + j, 0.0));
  control::AmpcRti::shift(seq, 1);
  std::vector<double> got;
  for (auto& q : seq) got.push_back(q.ct_prime[0]);
  EXPECT_EQ(got, (std::vector<double>{2, 3, 4, 5, 5}));
  control::AmpcRti::shift(seq, 2);
  got.clear();
  for (auto& q : seq) got.push_back(q.ct_prime[0]);
  EXPECT_EQ(got, (std::vector<double>{4, 5, 5, 5, 5}));
}

TEST(AmpcRti, AcceptedSequencesNeverLowerThePredictedHorizonPowerAndStayInBounds) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = tiny_greedy_state(plant);
  auto c = ampc({{"horizon_steps", "25"}, {"control_horizon_steps", "25"}});
  auto& a = dynamic_cast<control::AmpcRti&>(*c);
  const auto setup = setup_for(p);
  c->reset(setup);
  const auto run = test_support::run_recorded(plant, state, *c, setup, 40);
  const auto& r = run.result;
  for (std::size_t k = 0; k < run.rec.n_rows(); ++k) {
    EXPECT_GE(run.at(k, "accepted_power_Wstep"), run.at(k, "horizon_power_Wstep")) << "call " << k;
    EXPECT_GE(run.at(k, "trials"), 1.0);
  }
  for (const auto& q : a.sequence()) {
    for (double ct : q.ct_prime) EXPECT_TRUE(ct >= setup.bounds.ct_min && ct <= setup.bounds.ct_max);
    for (double y : q.yaw) EXPECT_TRUE(y >= setup.bounds.yaw_min && y <= setup.bounds.yaw_max);
  }
  EXPECT_EQ(r.violations_ct + r.violations_yaw, 0);
}

TEST(AmpcRti, PowerRisesWithinTheHorizonFromTheGreedySteadyState) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = tiny_greedy_state(plant);
  const double p_greedy = plant.outputs(state, model::TurbineCommands::uniform(2, 2.0, 0.0)).total_power();
  const long np = 30;
  auto c = ampc({{"horizon_steps", std::to_string(np)}, {"control_horizon_steps", std::to_string(np)}});
  const auto setup = setup_for(p);
  c->reset(setup);
  const auto r = test_support::run_recorded(plant, state, *c, setup, np).result;
  double best = 0;
  for (double pt : r.p_total_w) best = std::max(best, pt);
  EXPECT_GT(best, p_greedy * 1.001) << "greedy " << p_greedy;
  EXPECT_GT(r.p_total_w.back(), p_greedy);
}

TEST(AmpcRti, ShorterControlHorizonAndFixedStepRuleRun) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant, 200);
  for (auto kv : std::vector<std::vector<std::pair<std::string, std::string>>>{
           {{"horizon_steps", "20"}, {"control_horizon_steps", "8"}},
           {{"horizon_steps", "20"}, {"control_horizon_steps", "20"}, {"step_rule", "fixed"}},
           {{"horizon_steps", "20"}, {"control_horizon_steps", "10"}, {"receding_steps", "3"}, {"threads", "1"}}}) {
    auto c = ampc(kv);
    const auto setup = setup_for(p);
    c->reset(setup);
    auto s = state;
    const auto r = test_support::run_recorded(plant, s, *c, setup, 10).result;
    EXPECT_EQ(r.p_total_w.size(), 10u);
    EXPECT_EQ(r.violations_ct + r.violations_yaw, 0);
  }
}

TEST(AmpcRti, TwoThreadsGiveTheSameTrajectoryAsOne) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto s0 = tiny_greedy_state(plant, 200);
  std::vector<double> power[2];
  for (int threads = 1; threads <= 2; ++threads) {
    auto c = ampc({{"horizon_steps", "15"}, {"control_horizon_steps", "15"}, {"threads", std::to_string(threads)}});
    const auto setup = setup_for(p);
    c->reset(setup);
    auto s = s0;
    power[threads - 1] = test_support::run_recorded(plant, s, *c, setup, 12).result.p_total_w;
  }
  EXPECT_EQ(power[0], power[1]);
}

TEST(AmpcRti, BadSettingsAreRefusedWithKeyAndValue) {
  try {
    (void)ampc({{"horizon_steps", "10"}, {"control_horizon_steps", "20"}, {"step_rule", "linesearch"}, {"max_trial", "3"}});
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ampc_rti.control_horizon_steps = 20"), std::string::npos) << m;
    EXPECT_NE(m.find("ampc_rti.step_rule = linesearch"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'line_search'"), std::string::npos) << m;
    EXPECT_NE(m.find("ampc_rti.max_trial = 3"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'max_trials'"), std::string::npos) << m;
  }
}

TEST(AmpcRti, RefusesACaseWithAnotherNumberOfTurbines) {
  auto c = ampc({{"horizon_steps", "5"}, {"control_horizon_steps", "5"}});
  auto setup = setup_for(test_support::tiny_two_turbine_case());
  setup.n_turbines = 3;
  EXPECT_THROW(c->reset(setup), ConfigError);
}

TEST(AmpcRti, AKeptPlanThatBreaksTheModelDownIsReplacedByHoldingTheLastInputs) {
  // C'_T = 10 reverses the flow through the rotors until the upwind scheme breaks down (the CLI
  // test of a numerical failure); as the kept plan over a long horizon it cannot be predicted.
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_with_ct10_plan(p);
  {
    model::WindFarmModel probe(p, {});
    auto s = state;
    EXPECT_THROW(for (int k = 0; k < 400; ++k) probe.step(s, setup.initial_commands), NumericalError)
        << "the test needs a plan that breaks the model down within the horizon";
  }
  auto c = ampc({{"horizon_steps", "400"}, {"control_horizon_steps", "400"}, {"threads", "1"}});
  auto& a = dynamic_cast<control::AmpcRti&>(*c);
  c->reset(setup);
  const auto greedy = model::TurbineCommands::uniform(2, 2.0, 0.0);
  const auto out = plant.outputs(state, greedy);
  control::Measurements m = measurements(out, greedy, state);  // what was applied last: the greedy inputs
  m.flow_estimate = &state;
  const auto q = c->update(m);
  EXPECT_EQ(a.last_stats().base_failures, 1);
  for (double ct : q.ct_prime) EXPECT_LT(std::abs(ct - 2.0), 1.5) << "a step from the held inputs, not from C'_T = 10";
  // When the baseline (here the C'_T = 10 inputs themselves) breaks the model down too, the
  // controller applies it without an optimisation (counted as 3) instead of stopping the run;
  // the plant reports the breakdown if it happens.
  auto c2 = ampc({{"horizon_steps", "400"}, {"control_horizon_steps", "400"}, {"threads", "1"}});
  auto& a2 = dynamic_cast<control::AmpcRti&>(*c2);
  c2->reset(setup);
  m.applied = &setup.initial_commands;
  const auto q2 = c2->update(m);
  EXPECT_EQ(a2.last_stats().base_failures, 3);
  EXPECT_EQ(a2.last_stats().trials, 0);
  EXPECT_EQ(q2.ct_prime, setup.initial_commands.ct_prime);
  EXPECT_EQ(q2.yaw, setup.initial_commands.yaw);
}

TEST(AmpcRti, APlanThatReversesARotorsFlowIsRejectedUnlessAskedNotTo) {
  // Tiny case from its greedy state: C'_T = 10 reverses the downstream rotor's flow after about
  // 230 steps and diverges after about 247; a 243-step horizon sees the reversal only.
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_with_ct10_plan(p);
  {
    model::HorizonPredictor h(p, {});
    const std::vector<model::TurbineCommands> plan(243, setup.initial_commands);
    h.simulate(state, plan, false);
    ASSERT_LE(h.min_rotor_velocity(), 0.0) << "the test needs a plan that reverses a rotor's flow";
    const std::vector<model::TurbineCommands> greedy_plan(243, model::TurbineCommands::uniform(2, 2.0, 0.0));
    h.simulate(state, greedy_plan, false);
    EXPECT_GT(h.min_rotor_velocity(), 1.0);
  }
  const auto greedy = model::TurbineCommands::uniform(2, 2.0, 0.0);
  const auto out = plant.outputs(state, greedy);
  control::Measurements m = measurements(out, greedy, state);
  for (const char* reject : {"true", "false"}) {
    auto c = ampc({{"horizon_steps", "243"}, {"control_horizon_steps", "243"}, {"threads", "1"}, {"reject_reversed_flow", reject}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    c->update(m);
    EXPECT_EQ(a.last_stats().base_failures, std::string(reject) == "true" ? 1 : 0) << reject;
  }
}

// ---- The candidates of controllers.md §2.3a ----

namespace {
// One update of `c` from `state` with the greedy inputs applied last.
model::TurbineCommands update_once(control::Controller& c, const model::WindFarmModel& plant, const model::FlowState& state,
                                   const model::TurbineCommands& applied) {
  const auto out = plant.outputs(state, applied);
  return c.update(measurements(out, applied, state));
}

double max_abs_diff(const std::vector<model::TurbineCommands>& a, const std::vector<model::TurbineCommands>& b) {
  double d = 0;
  for (std::size_t j = 0; j < a.size(); ++j)
    for (std::size_t t = 0; t < a[j].ct_prime.size(); ++t)
      d = std::max({d, std::abs(a[j].ct_prime[t] - b[j].ct_prime[t]), std::abs(a[j].yaw[t] - b[j].yaw[t])});
  return d;
}
}  // namespace

TEST(AmpcRti, AuthorFreezeHoldsTheFirstInputAndDoesNotShift) {
  // dp_norm = 1 fires the no-change shortcut at every call after the first (the base never
  // changes by 100 %). The first call's line search leaves a sequence that varies along the
  // horizon, so a shift is visible.
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_for(p);
  std::vector<model::TurbineCommands> seq1[2], seq3[2];
  model::TurbineCommands q2[2], q3[2];
  int i = 0;
  for (const char* rule : {"author", "shift"}) {
    auto c = ampc({{"horizon_steps", "20"}, {"control_horizon_steps", "20"}, {"threads", "1"}, {"dp_norm", "1"},
                   {"freeze_rule", rule}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    const auto q1 = update_once(*c, plant, state, setup.initial_commands);
    EXPECT_EQ(a.last_stats().frozen, 0);
    ASSERT_GT(a.last_stats().accepted_trial, 0) << "the test needs a first call that changes the sequence";
    seq1[i] = a.sequence();
    q2[i] = update_once(*c, plant, state, q1);
    EXPECT_EQ(a.last_stats().frozen, 1) << rule;
    EXPECT_EQ(a.last_stats().trials, 0) << rule;
    q3[i] = update_once(*c, plant, state, q2[i]);
    EXPECT_EQ(a.last_stats().frozen, 1) << rule;
    seq3[i] = a.sequence();
    ++i;
  }
  ASSERT_GT(std::abs(seq1[0][1].ct_prime[0] - seq1[0][2].ct_prime[0]), 1e-6) << "the sequence must vary along the horizon";
  // Both rules shift once before the second call (its sequence was optimised): q_2 = q_1 of call 1.
  for (int r = 0; r < 2; ++r) EXPECT_EQ(q2[r].ct_prime, seq1[r][1].ct_prime);
  // author: held and not shifted — the third call applies the same input, the sequence is call 2's.
  EXPECT_EQ(q3[0].ct_prime, q2[0].ct_prime);
  EXPECT_EQ(q3[0].yaw, q2[0].yaw);
  auto once = seq1[0];
  control::AmpcRti::shift(once, 1);
  EXPECT_EQ(max_abs_diff(seq3[0], once), 0.0);
  // shift: the third call moves on along the sequence.
  EXPECT_EQ(q3[1].ct_prime, seq1[1][2].ct_prime);
  EXPECT_NE(q3[1].ct_prime, q2[1].ct_prime);
}

TEST(AmpcRti, AFrozenCallSolvesOnlyTheBasePredictionAndNoAdjoint) {
  // The no-change shortcut uses no gradient (issue 17): a frozen call is the base prediction's
  // N_p - 1 solves, no transposed solve; a call with a line search has its adjoint's N_p - 1
  // transposed solves besides the base's and the trials'.
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_for(p);
  constexpr int np = 20;
  for (const char* rule : {"author", "shift"}) {
    auto c = ampc({{"horizon_steps", std::to_string(np)}, {"control_horizon_steps", std::to_string(np)},
                   {"threads", "1"}, {"dp_norm", "1"}, {"freeze_rule", rule}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    const auto q1 = update_once(*c, plant, state, setup.initial_commands);
    ASSERT_EQ(a.last_stats().frozen, 0);
    EXPECT_GT(a.last_stats().krylov_adjoint, 0) << rule;
    EXPECT_GE(a.last_stats().linear_solves, 2 * (np - 1)) << rule;  // base and adjoint, then the trials
    const auto q2 = update_once(*c, plant, state, q1);
    ASSERT_EQ(a.last_stats().frozen, 1) << rule;
    EXPECT_EQ(a.last_stats().linear_solves, np - 1) << rule;
    EXPECT_EQ(a.last_stats().krylov_adjoint, 0) << rule;
    EXPECT_EQ(a.last_stats().adjoint_s, 0.0) << rule;
    (void)update_once(*c, plant, state, q2);
    EXPECT_EQ(a.last_stats().frozen, 1) << rule;
    EXPECT_EQ(a.last_stats().linear_solves, np - 1) << rule;
  }
}

TEST(AmpcRti, CtRateLimitHoldsAlongTheHorizonFromTheAppliedInput) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_for(p);
  const double r = 0.01;
  const auto largest_step = [&](const std::vector<model::TurbineCommands>& seq) {
    double d = 0;
    for (std::size_t t = 0; t < 2; ++t) {
      double prev = setup.initial_commands.ct_prime[t];
      for (const auto& q : seq) {
        d = std::max(d, std::abs(q.ct_prime[t] - prev));
        prev = q.ct_prime[t];
      }
    }
    return d;
  };
  for (const char* limit : {"0.01", "0"}) {
    auto c = ampc({{"horizon_steps", "20"}, {"control_horizon_steps", "20"}, {"threads", "1"},
                   {"ct_rate_limit_per_step", limit}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    const auto q = update_once(*c, plant, state, setup.initial_commands);
    ASSERT_GT(a.last_stats().accepted_trial, 0) << limit;
    if (std::string(limit) == "0") {
      EXPECT_GT(largest_step(a.sequence()), 5 * r) << "without the limit the step must be larger than it";
      continue;
    }
    EXPECT_LE(largest_step(a.sequence()), r * (1 + 1e-12));
    EXPECT_LE(std::abs(q.ct_prime[0] - 2.0), r * (1 + 1e-12));
    for (const auto& s : a.sequence())
      for (double ct : s.ct_prime) EXPECT_TRUE(ct >= setup.bounds.ct_min && ct <= setup.bounds.ct_max);
  }
}

TEST(AmpcRti, SharedStepNormalisationMovesYawBySixteenthOfTheCtStepPerUnitGradient) {
  // One fixed step from the greedy sequence: ΔC'_T = α_ν g_ν and Δγ [deg] = α_γ g_γ [per deg],
  // with α_ν = δ_ν / max|g_ν| and, shared, α_γ = α_ν / 16; separate, α_γ = δ_γ / max|g_γ|.
  // The gradient comes from a predictor of its own.
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_for(p);
  const long np = 12;
  model::HorizonPredictor h(p, {});
  const std::vector<model::TurbineCommands> greedy(np, setup.initial_commands);
  h.simulate(state, greedy, true);
  std::vector<Eigen::VectorXd> g;
  h.gradient(greedy, {}, g);
  double gmax_ct = 0, gmax_yaw = 0;
  for (const auto& v : g) {
    gmax_ct = std::max(gmax_ct, v.head(2).cwiseAbs().maxCoeff());
    gmax_yaw = std::max(gmax_yaw, v.tail(2).cwiseAbs().maxCoeff() * M_PI / 180.0);  // per degree
  }
  const double step_ct = 0.05, step_yaw = 0.5;
  for (const char* norm : {"shared", "separate"}) {
    auto c = ampc({{"horizon_steps", std::to_string(np)}, {"control_horizon_steps", std::to_string(np)},
                   {"step_rule", "fixed"}, {"fixed_step_ct", "0.05"}, {"fixed_step_yaw_deg", "0.5"},
                   {"step_normalisation", norm}, {"threads", "1"}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    update_once(*c, plant, state, setup.initial_commands);
    const double alpha_ct = step_ct / gmax_ct;
    const double alpha_yaw = std::string(norm) == "shared" ? alpha_ct / 16 : step_yaw / gmax_yaw;
    for (long j = 0; j < np; ++j) {
      for (int t = 0; t < 2; ++t) {
        const auto& q = a.sequence()[static_cast<std::size_t>(j)];
        EXPECT_NEAR(q.ct_prime[t] - 2.0, alpha_ct * g[j][t], 1e-9 * step_ct) << norm << " j " << j;
        const double dyaw_deg = q.yaw[t] * 180.0 / M_PI;
        const double g_per_deg = g[j][2 + t] * M_PI / 180.0;
        EXPECT_NEAR(dyaw_deg, alpha_yaw * g_per_deg, 1e-9 * std::abs(alpha_yaw * gmax_yaw)) << norm << " j " << j;
      }
    }
  }
}

TEST(AmpcRti, RelaxedFirstPredictionStepIsTheModelsFirstStepRelaxation) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  ASSERT_GT(state.step, 0);
  const std::vector<model::TurbineCommands> q = {{{1.8, 2.2}, {0.1, -0.1}}, {{1.9, 2.0}, {0.0, 0.05}}, {{2.0, 2.0}, {0.0, 0.0}}};
  // Spec wfsim-model.md §5.2 item 5: X_1 = 0.9 X_0 + 0.1 X*_1 with X*_1 the unrelaxed step's solve.
  auto unrelaxed = state;
  plant.step(unrelaxed, q[0]);
  const Eigen::VectorXd expected = 0.9 * state.x + 0.1 * unrelaxed.x;
  // The model's own first step of a fresh state.
  auto fresh = state;
  fresh.step = 0;
  plant.step(fresh, q[0]);
  model::HorizonPredictor h(p, {});
  h.set_first_step_relaxation(true);
  const double j_relaxed = h.simulate(state, q, false);
  EXPECT_LT((h.solutions()[0] - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((h.solutions()[0] - fresh.x).norm(), 1e-12 * expected.norm());
  // The second step is not relaxed: it is the model's step from X_1.
  auto x1 = fresh;
  x1.step = 7;
  plant.step(x1, q[1]);
  EXPECT_LT((h.solutions()[1] - x1.x).norm(), 1e-12 * x1.x.norm());
  h.set_first_step_relaxation(false);
  EXPECT_GT(std::abs(h.simulate(state, q, false) - j_relaxed), 1e-6 * j_relaxed);

  // The controller's predictions with the option: its base horizon power is the relaxed one.
  const auto setup = setup_for(p);
  const std::vector<model::TurbineCommands> greedy(10, setup.initial_commands);
  model::HorizonPredictor hr(p, {});
  hr.set_first_step_relaxation(true);
  const double base_relaxed = hr.simulate(state, greedy, false);
  for (const char* on : {"true", "false"}) {
    auto c = ampc({{"horizon_steps", "10"}, {"control_horizon_steps", "10"}, {"threads", "1"},
                   {"prediction_first_step_relaxed", on}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    update_once(*c, plant, state, setup.initial_commands);
    if (std::string(on) == "true")
      EXPECT_NEAR(a.last_stats().horizon_power, base_relaxed, 1e-9 * base_relaxed);
    else
      EXPECT_GT(std::abs(a.last_stats().horizon_power - base_relaxed), 1e-6 * base_relaxed);
  }
  // Only WFSim's one-iteration first step of a uniform start is known to the adjoint.
  auto steady = p;
  steady.start_uniform = false;
  auto c = ampc({{"horizon_steps", "5"}, {"control_horizon_steps", "5"}, {"prediction_first_step_relaxed", "true"}});
  EXPECT_THROW(c->reset(setup_for(steady)), ConfigError);
}

TEST(AmpcRti, BadCandidateOptionsNameKeyValueAndWhatIsAllowed) {
  try {
    (void)ampc({{"step_normalisation", "one"}, {"freeze_rule", "hold"}, {"ct_rate_limit_per_step", "-0.4"},
                {"prediction_first_step_relaxed", "maybe"}});
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    for (const char* f : {"ampc_rti.step_normalisation = one", "separate", "shared", "ampc_rti.freeze_rule = hold", "author",
                          "ampc_rti.ct_rate_limit_per_step = -0.4", "0 for no rate limit",
                          "ampc_rti.prediction_first_step_relaxed = maybe"})
      EXPECT_NE(m.find(f), std::string::npos) << f << " in\n" << m;
  }
}

TEST(AmpcRti, TerminalRewardAddsTheSteadySensitivityAtThePredictedTerminalStateToTheLastInput) {
  // One fixed step from the greedy sequence (separate normalisation): ΔC'_T,j = α_ν G_j with
  // G = the horizon gradient plus, on the last input, w Sᵀ1 from SFO's steady sensitivity at
  // X_{Np−1}, the state the greedy sequence reaches; α_ν = δ_ν / max|G_ν|. S computed here from a
  // model stepped on its own.
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  auto setup = setup_for(p);
  setup.initial_commands = model::TurbineCommands::uniform(2, 1.8, 0.0);  // not the optimum: S ≠ 0
  const long np = 10;
  const double w = 30.0;
  model::HorizonPredictor h(p, {});
  const std::vector<model::TurbineCommands> seq(np, setup.initial_commands);
  h.simulate(state, seq, true);
  std::vector<Eigen::VectorXd> g;
  h.gradient(seq, {}, g);
  auto xt = state;
  for (long k = 0; k + 1 < np; ++k) plant.step(xt, setup.initial_commands);
  model::SteadySensitivity sens(plant);
  sens.linearize(xt, setup.initial_commands);
  const Eigen::VectorXd s = sens.adjoint(Eigen::VectorXd::Ones(2));
  g[np - 1] += w * s;
  double gmax = 0;
  for (const auto& v : g) gmax = std::max(gmax, v.head(2).cwiseAbs().maxCoeff());
  ASSERT_GT(std::abs(w * s[0]), 0.1 * gmax) << "the test needs a terminal term that matters";
  auto c = ampc({{"horizon_steps", std::to_string(np)}, {"control_horizon_steps", std::to_string(np)},
                 {"step_rule", "fixed"}, {"fixed_step_ct", "0.05"}, {"threads", "1"}, {"terminal_weight", "30"},
                 {"terminal_cost", "first_order"}});
  auto& a = dynamic_cast<control::AmpcRti&>(*c);
  c->reset(setup);
  update_once(*c, plant, state, setup.initial_commands);
  for (long j = 0; j < np; ++j)
    for (int t = 0; t < 2; ++t)
      EXPECT_NEAR(a.sequence()[static_cast<std::size_t>(j)].ct_prime[t] - 1.8, 0.05 / gmax * g[j][t], 1e-7 * 0.05)
          << "j " << j << " turbine " << t;
  EXPECT_THROW((void)ampc({{"terminal_weight", "-1"}}), ConfigError);
}

TEST(AmpcRti, FixedStepRuleReportsNoTrialAndNoPowerOfTheUnsimulatedPlan) {
  // step_rule fixed takes one projected step without simulating it: the only prediction of the
  // call is the base, so no accepted trial and no accepted power may be reported for the step.
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_for(p);
  auto c = ampc({{"horizon_steps", "10"}, {"control_horizon_steps", "10"}, {"step_rule", "fixed"}, {"threads", "1"}});
  auto& a = dynamic_cast<control::AmpcRti&>(*c);
  c->reset(setup);
  const auto before = a.sequence();
  update_once(*c, plant, state, setup.initial_commands);
  ASSERT_GT(max_abs_diff(before, a.sequence()), 1e-3) << "the test needs a step that changes the plan";
  const auto& s = a.last_stats();
  EXPECT_EQ(s.forward_simulations, 1);
  EXPECT_EQ(s.trials, 0);
  EXPECT_EQ(s.accepted_trial, 0);
  EXPECT_TRUE(std::isfinite(s.horizon_power));
  EXPECT_TRUE(std::isnan(s.accepted_power)) << "reported " << s.accepted_power << " for a plan never simulated";
  std::vector<double> sig(c->signal_names().size());
  c->signals(sig);
  const auto names = c->signal_names();
  const auto col = [&](const std::string& n) { return sig[static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin())]; };
  EXPECT_TRUE(std::isnan(col("accepted_power_Wstep")));
  EXPECT_EQ(col("accepted_trial"), 0.0);
}

TEST(AmpcRti, AcceptedPlanIsNotBelowTheBaseWhenBothAreResimulatedByAFreshPredictor) {
  // Independent of what the controller logs: at each call, the shifted plan it started from (the
  // base) and the plan it accepted are both predicted by a new HorizonPredictor from the same
  // state, without warm starts; the accepted one's 𝒥 must not be lower.
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = tiny_greedy_state(plant);
  const long np = 25;
  auto c = ampc({{"horizon_steps", std::to_string(np)}, {"control_horizon_steps", std::to_string(np)}});
  auto& a = dynamic_cast<control::AmpcRti&>(*c);
  const auto setup = setup_for(p);
  c->reset(setup);
  model::TurbineCommands applied = setup.initial_commands;
  auto out = plant.outputs(state, applied);
  int improved = 0;
  for (long k = 0; k < 30; ++k) {
    auto base = a.sequence();
    if (k > 0) control::AmpcRti::shift(base, 1);
    const auto q = c->update(measurements(out, applied, state));
    const auto& s = a.last_stats();
    if (s.base_failures == 0) {
      model::HorizonPredictor fresh(p, setup.solver_options);
      const double j_base = fresh.simulate(state, base, false);
      const double j_accepted = fresh.simulate(state, a.sequence(), false);
      EXPECT_GE(j_accepted, j_base * (1 - 1e-12)) << "call " << k;
      if (s.accepted_trial > 0) {
        EXPECT_NEAR(j_accepted, s.accepted_power, 1e-8 * std::abs(j_accepted)) << "call " << k << ": the logged 𝒥 is the applied plan's";
        improved += j_accepted > j_base * (1 + 1e-9);
      }
    }
    applied = q;
    out = plant.step(state, q);
  }
  EXPECT_GE(improved, 10) << "the test needs calls that change the plan";
}

// Issue 24 item 5: the defaults are the bench's ampc_rti row (the author's rule, controllers.md
// §2.3a), ampc_rti.yaml states them, and ampc_rti_spec_delta.yaml is the spec's proposal.
TEST(AmpcRti, DefaultsAreTheAuthorsRuleAndTheShippedFilesStateThemAndTheSpecProposal) {
  const auto defaults = ampc_defaults({})->config_json();
  EXPECT_EQ(defaults["step_normalisation"], "shared");
  EXPECT_EQ(defaults["init_step_ct"], 4.0);
  EXPECT_EQ(defaults["dp_norm"], 0.002);
  EXPECT_EQ(defaults["freeze_rule"], "author");
  EXPECT_EQ(defaults["ct_rate_limit_per_step"], 0.4);
  EXPECT_EQ(defaults["prediction_first_step_relaxed"], "auto");
  const std::string dir = std::string(WFLAB_SOURCE_DIR) + "/cases/controllers/";
  auto shipped = io::load_controller_settings(dir + "ampc_rti.yaml", "ampc_rti");
  EXPECT_EQ(control::make_controller("ampc_rti", shipped)->config_json(), defaults);
  auto spec = io::load_controller_settings(dir + "ampc_rti_spec_delta.yaml", "ampc_rti");
  EXPECT_EQ(control::make_controller("ampc_rti", spec)->config_json(), ampc({})->config_json());
  EXPECT_NE(ampc({})->config_json(), defaults);
  // auto: relaxed on a case whose first step is WFSim's relaxed one, not elsewhere (no error).
  const auto p = test_support::tiny_two_turbine_case();
  ASSERT_TRUE(p.start_uniform);
  auto c = ampc_defaults({{"horizon_steps", "5"}, {"control_horizon_steps", "5"}});
  c->reset(setup_for(p));
  EXPECT_EQ(c->config_json()["resolved_prediction_first_step_relaxed"], true);
  auto steady = p;
  steady.start_uniform = false;
  c->reset(setup_for(steady));
  EXPECT_EQ(c->config_json()["resolved_prediction_first_step_relaxed"], false);
}

// Issue 24 item 1: with terminal_cost steady_power the last input's gradient carries w_T ∇P_ss(q_N),
// the steady adjoint at the steady state of holding q_N (one fixed step shows the gradient).
TEST(AmpcRti, SteadyTerminalCostAddsTheSteadyPowerGradientOfTheLastInput) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  auto setup = setup_for(p);
  setup.initial_commands = model::TurbineCommands::uniform(2, 1.8, 0.0);
  const long np = 10;
  const double w = 30.0;
  model::HorizonPredictor h(p, {});
  const std::vector<model::TurbineCommands> seq(np, setup.initial_commands);
  h.simulate(state, seq, true);
  std::vector<Eigen::VectorXd> g;
  h.gradient(seq, {}, g);
  control::SteadyTerminalCost t(p, {}, control::TerminalCost::steady_power, w, 1e6, 0, 0);
  const auto tv = t.evaluate(h.terminal_state(), setup.initial_commands, true);
  g[np - 1] += tv.gradient;
  double gmax = 0;
  for (const auto& v : g) gmax = std::max(gmax, v.head(2).cwiseAbs().maxCoeff());
  ASSERT_GT(std::abs(tv.gradient[0]), 0.1 * gmax) << "the test needs a terminal term that matters";
  auto c = ampc({{"horizon_steps", std::to_string(np)}, {"control_horizon_steps", std::to_string(np)},
                 {"step_rule", "fixed"}, {"fixed_step_ct", "0.05"}, {"threads", "1"}, {"terminal_weight", "30"}});
  auto& a = dynamic_cast<control::AmpcRti&>(*c);
  c->reset(setup);
  update_once(*c, plant, state, setup.initial_commands);
  for (long j = 0; j < np; ++j)
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(a.sequence()[static_cast<std::size_t>(j)].ct_prime[k] - 1.8, 0.05 / gmax * g[j][k], 1e-7 * 0.05)
          << "j " << j << " turbine " << k;
  EXPECT_NEAR(a.last_stats().terminal_power, tv.farm_power_w, 1e-9 * tv.farm_power_w);
  EXPECT_NEAR(a.last_stats().terminal_value, w * tv.farm_power_w, 1e-9 * w * tv.farm_power_w);
}

// With the steady terminal cost in every trial, the line search still only accepts plans whose
// value (horizon power plus terminal cost) is above the base's, and on either thread count.
TEST(AmpcRti, SteadyTerminalCostLineSearchAcceptsOnlyImprovementsOnOneOrTwoThreads) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto s0 = tiny_greedy_state(plant);
  for (const char* kind : {"steady_power", "sfo_cost"}) {
    std::vector<double> power[2];
    for (int threads = 1; threads <= 2; ++threads) {
      auto c = ampc({{"horizon_steps", "12"}, {"control_horizon_steps", "12"}, {"threads", std::to_string(threads)},
                     {"terminal_weight", "50"}, {"terminal_cost", kind}, {"terminal_p_ref_w", "2e6"}});
      const auto setup = setup_for(p);
      c->reset(setup);
      auto s = s0;
      const auto run = test_support::run_recorded(plant, s, *c, setup, 8);
      power[threads - 1] = run.result.p_total_w;
      for (std::size_t k = 0; k < run.rec.n_rows(); ++k) {
        EXPECT_GE(run.at(k, "accepted_power_Wstep"), run.at(k, "horizon_power_Wstep")) << kind << " call " << k;
        EXPECT_GT(run.at(k, "terminal_power_W"), 0.0);
      }
    }
    for (std::size_t k = 0; k < power[0].size(); ++k) EXPECT_NEAR(power[0][k], power[1][k], 1e-8 * power[0][k]) << kind;
  }
  EXPECT_THROW((void)ampc({{"terminal_cost", "quadratic"}}), ConfigError);
}

// Issue 24 item 3: a second gradient step per update starts from the first's accepted plan and
// only ever adds to its value; iterations_per_update 1 is one step.
TEST(AmpcRti, MoreIterationsPerUpdateNeverLowerTheAcceptedHorizonPower) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_for(p);
  double accepted[3] = {0, 0, 0};
  long trials[3] = {0, 0, 0};
  for (int it : {1, 2, 4}) {
    auto c = ampc({{"horizon_steps", "15"}, {"control_horizon_steps", "15"}, {"iterations_per_update", std::to_string(it)}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    update_once(*c, plant, state, setup.initial_commands);
    const int i = it == 1 ? 0 : it == 2 ? 1 : 2;
    accepted[i] = a.last_stats().accepted_power;
    trials[i] = a.last_stats().trials;
    EXPECT_LE(a.last_stats().iterations, it);
    EXPECT_GE(a.last_stats().iterations, 1);
    if (it == 1) {
      EXPECT_EQ(a.last_stats().iterations, 1);
    }
  }
  EXPECT_GE(accepted[1], accepted[0]);
  EXPECT_GE(accepted[2], accepted[1]);
  EXPECT_GT(trials[1], trials[0]) << "the second iteration ran a line search";
  EXPECT_THROW((void)ampc({{"iterations_per_update", "0"}}), ConfigError);
  EXPECT_THROW((void)ampc({{"iterations_per_update", "2"}, {"step_rule", "fixed"}}), ConfigError);
}

// Issue 24 item 2: the first plan from given inputs (an optimum.json's), or from a local steady
// optimisation of the model (optim::optimize from the applied inputs), and shifts that append it.
TEST(AmpcRti, InitialGuessIsTheGivenInputsOrTheModelsLocalSteadyOptimum) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_for(p);
  const std::vector<std::pair<std::string, std::string>> frozen_plan = {
      {"horizon_steps", "6"}, {"control_horizon_steps", "6"}, {"step_rule", "fixed"}, {"fixed_step_ct", "0"},
      {"fixed_step_yaw_deg", "0"}, {"threads", "1"}};
  auto with = [&](std::vector<std::pair<std::string, std::string>> kv) {
    kv.insert(kv.begin(), frozen_plan.begin(), frozen_plan.end());
    return ampc(kv);
  };
  {
    auto c = with({{"initial_guess", "given"}, {"initial_guess_ct_prime", "1.5,2.2"}, {"initial_guess_yaw_deg", "4,-3"}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    for (const auto& q : a.sequence()) {
      EXPECT_EQ(q.ct_prime, (std::vector<double>{1.5, 2.2}));
      EXPECT_NEAR(q.yaw[0], 4 * std::numbers::pi / 180, 1e-15);
      EXPECT_NEAR(q.yaw[1], -3 * std::numbers::pi / 180, 1e-15);
    }
    const auto q0 = update_once(*c, plant, state, setup.initial_commands);
    EXPECT_EQ(q0.ct_prime, (std::vector<double>{1.5, 2.2}));
  }
  {
    auto c = with({{"initial_guess", "steady_optimum"}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    // optim/ is above control/: the program registers the optimiser (as wflab's main() does).
    control::set_steady_optimiser(nullptr);
    EXPECT_THROW(c->reset(setup), ConfigError);
    control::set_steady_optimiser([](const model::ModelParams& params, const solver::SolverOptions& options,
                                     const control::Bounds& bounds, const model::TurbineCommands& start,
                                     const control::SteadyOptimumRequest&) {
      optim::SteadyObjective objective(params, options, optim::Objective::power);
      optim::OptimizerOptions o;
      o.bounds = bounds;
      o.verify_steps = 0;
      o.threads = 1;
      return optim::optimize(objective, {optim::Start{"applied", start}}, o).best.q;
    });
    c->reset(setup);
    const auto q0 = update_once(*c, plant, state, setup.initial_commands);
    optim::SteadyObjective f(p, {}, optim::Objective::power);
    optim::OptimizerOptions o;
    o.bounds = setup.bounds;
    o.verify_steps = 0;
    const auto best = optim::optimize(f, {optim::Start{"applied", setup.initial_commands}}, o).best.q;
    for (int t = 0; t < 2; ++t) {
      EXPECT_DOUBLE_EQ(q0.ct_prime[t], best.ct_prime[t]);
      EXPECT_DOUBLE_EQ(q0.yaw[t], best.yaw[t]);
    }
    EXPECT_GT(a.last_stats().initial_guess_s, 0.0);
    EXPECT_GT(best.ct_prime[0], 0.0);
  }
  // shift_fill initial_guess: the shifted plan's end is the guess, not the last input. Two calls with
  // a fixed step each: with `last` the end moves twice from the guess, with `initial_guess` once.
  double end_offset[2] = {0, 0};
  for (int fill = 0; fill < 2; ++fill) {
    auto c = ampc({{"horizon_steps", "6"}, {"control_horizon_steps", "6"}, {"threads", "1"}, {"step_rule", "fixed"},
                   {"initial_guess", "given"}, {"initial_guess_ct_prime", "1.5,2.2"}, {"initial_guess_yaw_deg", "0,0"},
                   {"shift_fill", fill == 0 ? "last" : "initial_guess"}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    auto q = update_once(*c, plant, state, setup.initial_commands);
    const double first = std::abs(a.sequence().back().ct_prime[0] - 1.5);
    EXPECT_GT(first, 1e-6) << "the fixed step moved the last input";
    q = update_once(*c, plant, state, q);
    end_offset[fill] = std::abs(a.sequence().back().ct_prime[0] - 1.5);
    if (fill == 1) {
      EXPECT_LT(end_offset[fill], 1.5 * first);
    }
  }
  EXPECT_GT(end_offset[0], 1.5 * end_offset[1]);
  EXPECT_THROW((void)ampc({{"initial_guess", "given"}}), ConfigError);
  EXPECT_THROW((void)ampc({{"shift_fill", "initial_guess"}}), ConfigError);
  EXPECT_THROW((void)ampc({{"initial_guess_ct_prime", "1,2"}, {"initial_guess_yaw_deg", "0,0"}}), ConfigError);
  auto wrong = ampc({{"initial_guess", "given"}, {"initial_guess_ct_prime", "1,2,3"}, {"initial_guess_yaw_deg", "0,0,0"}});
  EXPECT_THROW(wrong->reset(setup), ConfigError);
}

// initial_guess_objective and initial_guess_verify_steps reach the registered steady optimiser as
// its request (the SFO weights converted to per rad²), the guess it returns is the first plan, a
// guess it cannot find (NumericalError) leaves the held inputs, and the keys are refused without
// steady_optimum. (wflab's own optimiser with these requests: tests/cli/test_ampc_initial_guess.cpp.)
TEST(AmpcRti, SteadyOptimumGuessPassesItsObjectiveAndReachabilityCheckToTheOptimiser) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  const auto state = tiny_greedy_state(plant);
  const auto setup = setup_for(p);
  std::vector<control::SteadyOptimumRequest> seen;
  bool fail = false;
  control::set_steady_optimiser([&](const model::ModelParams&, const solver::SolverOptions&, const control::Bounds&,
                                    const model::TurbineCommands& start, const control::SteadyOptimumRequest& r) {
    seen.push_back(r);
    if (fail) throw NumericalError(0, 0.0, "test optimiser", "no reachable point");
    model::TurbineCommands q = start;
    q.ct_prime = {1.25, 1.75};
    q.yaw = {0.1, -0.05};
    return q;
  });
  const std::vector<std::pair<std::string, std::string>> frozen_plan = {
      {"horizon_steps", "6"}, {"control_horizon_steps", "6"}, {"step_rule", "fixed"}, {"fixed_step_ct", "0"},
      {"fixed_step_yaw_deg", "0"}, {"threads", "1"}, {"initial_guess", "steady_optimum"}};
  auto with = [&](std::vector<std::pair<std::string, std::string>> kv) {
    kv.insert(kv.begin(), frozen_plan.begin(), frozen_plan.end());
    return ampc(kv);
  };
  {
    auto c = with({});  // the defaults: the farm power, no check (the guess as before these keys)
    c->reset(setup);
    (void)update_once(*c, plant, state, setup.initial_commands);
    ASSERT_EQ(seen.size(), 1u);
    EXPECT_EQ(seen[0].objective, control::GuessObjective::power);
    EXPECT_EQ(seen[0].verify_steps, 0);
  }
  {
    auto c = with({{"initial_guess_objective", "sfo_cost"}, {"initial_guess_verify_steps", "700"},
                   {"terminal_p_ref_w", "4e6"}, {"terminal_mu", "0.01"}, {"terminal_mu_yaw_per_deg2", "2e-5"}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    const auto q0 = update_once(*c, plant, state, setup.initial_commands);
    ASSERT_EQ(seen.size(), 2u);
    EXPECT_EQ(seen[1].objective, control::GuessObjective::sfo_cost);
    EXPECT_EQ(seen[1].verify_steps, 700);
    EXPECT_EQ(seen[1].p_ref_w, 4e6);
    EXPECT_EQ(seen[1].mu, 0.01);
    EXPECT_NEAR(seen[1].mu_yaw_per_rad2, 2e-5 * (180 / std::numbers::pi) * (180 / std::numbers::pi), 1e-15);
    EXPECT_EQ(q0.ct_prime, (std::vector<double>{1.25, 1.75}));
    EXPECT_EQ(q0.yaw, (std::vector<double>{0.1, -0.05}));
    const auto cfg = a.config_json();
    EXPECT_EQ(cfg["initial_guess_objective"], "sfo_cost");
    EXPECT_EQ(cfg["initial_guess_verify_steps"], 700);
    EXPECT_EQ(cfg["resolved_initial_guess"]["ct_prime"], (std::vector<double>{1.25, 1.75}));
  }
  {
    fail = true;  // nothing reachable: the plan starts from the held inputs, no guess is reported
    auto c = with({{"initial_guess_verify_steps", "700"}});
    auto& a = dynamic_cast<control::AmpcRti&>(*c);
    c->reset(setup);
    const auto q0 = update_once(*c, plant, state, setup.initial_commands);
    EXPECT_EQ(q0.ct_prime, setup.initial_commands.ct_prime);
    EXPECT_EQ(q0.yaw, setup.initial_commands.yaw);
    EXPECT_TRUE(a.config_json()["resolved_initial_guess"].is_null());
  }
  control::set_steady_optimiser(nullptr);
  EXPECT_THROW((void)ampc({{"initial_guess_verify_steps", "10"}}), ConfigError);
  EXPECT_THROW((void)ampc({{"initial_guess_objective", "sfo_cost"}}), ConfigError);
  EXPECT_THROW((void)ampc({{"initial_guess", "given"}, {"initial_guess_ct_prime", "1,2"}, {"initial_guess_yaw_deg", "0,0"},
                           {"initial_guess_verify_steps", "10"}}), ConfigError);
  EXPECT_THROW((void)ampc({{"initial_guess", "steady_optimum"}, {"initial_guess_verify_steps", "-1"}}), ConfigError);
  EXPECT_THROW((void)ampc({{"initial_guess", "steady_optimum"}, {"initial_guess_objective", "energy"}}), ConfigError);
}
