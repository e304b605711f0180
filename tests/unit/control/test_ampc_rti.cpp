// AMPC-RTI (controllers.md §2): shift-and-repeat, line-search acceptance, bounds, the rise of
// the power from a greedy steady state within the horizon, strict configuration.
#include <gtest/gtest.h>

#include "wflab/control/ampc_rti.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "../../support/small_cases.hpp"

using namespace wflab;

namespace {

control::ControlSetup setup_for(const model::ModelParams& p) {
  control::ControlSetup s;
  s.n_turbines = p.turbines.size();
  s.initial_commands = model::TurbineCommands::uniform(s.n_turbines, 2.0, 0.0);
  s.model_params = p;
  return s;
}

// The tiny case's greedy steady state.
model::FlowState tiny_greedy_state(model::WindFarmModel& plant) {
  auto state = plant.initial_state();
  for (int k = 0; k < 300; ++k) plant.step(state, model::TurbineCommands::uniform(2, 2.0, 0.0));
  return state;
}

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

std::unique_ptr<control::Controller> ampc(std::vector<std::pair<std::string, std::string>> kv) {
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
  auto state = plant.initial_state();
  for (int k = 0; k < 300; ++k) plant.step(state, model::TurbineCommands::uniform(2, 2.0, 0.0));  // greedy steady
  auto c = ampc({{"horizon_steps", "25"}, {"control_horizon_steps", "25"}});
  auto& a = dynamic_cast<control::AmpcRti&>(*c);
  const auto setup = setup_for(p);
  c->reset(setup);
  harness::Estimator est("perfect");
  io::TimeseriesRecorder rec(2, harness::extra_columns(*c));
  const auto r = harness::run_closed_loop(plant, state, *c, est, setup, 40, rec);
  for (std::size_t k = 0; k < rec.n_rows(); ++k) {
    const auto row = rec.row(k);
    const auto& names = rec.column_names();
    auto col = [&](const std::string& n) { return row[static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin())]; };
    EXPECT_GE(col("accepted_power_Wstep"), col("horizon_power_Wstep")) << "call " << k;
    EXPECT_GE(col("trials"), 1.0);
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
  auto state = plant.initial_state();
  const auto greedy = model::TurbineCommands::uniform(2, 2.0, 0.0);
  for (int k = 0; k < 300; ++k) plant.step(state, greedy);
  const double p_greedy = plant.outputs(state, greedy).total_power();
  const long np = 30;
  auto c = ampc({{"horizon_steps", std::to_string(np)}, {"control_horizon_steps", std::to_string(np)}});
  const auto setup = setup_for(p);
  c->reset(setup);
  harness::Estimator est("perfect");
  io::TimeseriesRecorder rec(2, harness::extra_columns(*c));
  const auto r = harness::run_closed_loop(plant, state, *c, est, setup, np, rec);
  double best = 0;
  for (double pt : r.p_total_w) best = std::max(best, pt);
  EXPECT_GT(best, p_greedy * 1.001) << "greedy " << p_greedy;
  EXPECT_GT(r.p_total_w.back(), p_greedy);
}

TEST(AmpcRti, ShorterControlHorizonAndFixedStepRuleRun) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = plant.initial_state();
  for (int k = 0; k < 200; ++k) plant.step(state, model::TurbineCommands::uniform(2, 2.0, 0.0));
  for (auto kv : std::vector<std::vector<std::pair<std::string, std::string>>>{
           {{"horizon_steps", "20"}, {"control_horizon_steps", "8"}},
           {{"horizon_steps", "20"}, {"control_horizon_steps", "20"}, {"step_rule", "fixed"}},
           {{"horizon_steps", "20"}, {"control_horizon_steps", "10"}, {"receding_steps", "3"}, {"threads", "1"}}}) {
    auto c = ampc(kv);
    const auto setup = setup_for(p);
    c->reset(setup);
    harness::Estimator est("perfect");
    io::TimeseriesRecorder rec(2, harness::extra_columns(*c));
    auto s = state;
    const auto r = harness::run_closed_loop(plant, s, *c, est, setup, 10, rec);
    EXPECT_EQ(r.p_total_w.size(), 10u);
    EXPECT_EQ(r.violations_ct + r.violations_yaw, 0);
  }
}

TEST(AmpcRti, TwoThreadsGiveTheSameTrajectoryAsOne) {
  const auto p = test_support::tiny_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto s0 = plant.initial_state();
  for (int k = 0; k < 200; ++k) plant.step(s0, model::TurbineCommands::uniform(2, 2.0, 0.0));
  std::vector<double> power[2];
  for (int threads = 1; threads <= 2; ++threads) {
    auto c = ampc({{"horizon_steps", "15"}, {"control_horizon_steps", "15"}, {"threads", std::to_string(threads)}});
    const auto setup = setup_for(p);
    c->reset(setup);
    harness::Estimator est("perfect");
    io::TimeseriesRecorder rec(2, harness::extra_columns(*c));
    auto s = s0;
    power[threads - 1] = harness::run_closed_loop(plant, s, *c, est, setup, 12, rec).p_total_w;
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
