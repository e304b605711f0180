// The harness: timeline of controllers.md §0.1, bounds enforcement, timing, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "wflab/control/registry.hpp"
#include "wflab/core/error.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/metrics.hpp"
#include "wflab/harness/run_summary.hpp"
#include "../../support/control_setup.hpp"
#include "../../support/small_cases.hpp"

using namespace wflab;

namespace {

// Records what it was given; returns a scripted command.
class Probe final : public control::Controller {
 public:
  std::vector<std::vector<double>> seen_power;
  std::vector<std::vector<double>> seen_applied_ct;
  std::vector<double> seen_t;
  bool saw_estimate = false;
  model::TurbineCommands next = model::TurbineCommands::uniform(2, 2.0, 0.0);
  bool wants_estimate = true;
  std::string_view name() const override { return "probe"; }
  bool needs_flow_estimate() const override { return wants_estimate; }
  void reset(const control::ControlSetup&) override {}
  long fail_at = -1;  // update() throws a prediction failure at this call
  model::TurbineCommands update(const control::Measurements& m) override {
    if (m.k == fail_at) throw NumericalError(1234, 5678.0, "u momentum equation at u[3][24]", "a_P = 0");
    seen_power.emplace_back(m.power_w.begin(), m.power_w.end());
    seen_applied_ct.push_back(m.applied->ct_prime);
    seen_t.push_back(m.t_s);
    saw_estimate = m.flow_estimate != nullptr;
    return next;
  }
  std::vector<std::string> signal_names() const override { return {"probe_signal"}; }
  void signals(std::span<double> out) const override { out[0] = 42.0; }
  nlohmann::json config_json() const override { return {}; }
};

control::ControlSetup setup_for(const model::ModelParams& p) { return test_support::greedy_setup_for(p); }

}  // namespace

TEST(ClosedLoop, ControllerSeesLastStepsPowerAndAppliedInputs) {
  const auto p = test_support::small_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = plant.initial_state();
  Probe probe;
  probe.next = model::TurbineCommands::uniform(2, 1.5, 0.1);
  harness::Estimator est("perfect");
  const auto setup = setup_for(p);
  io::TimeseriesRecorder rec(2, harness::extra_columns(probe));
  const auto r = harness::run_closed_loop(plant, state, probe, est, setup, 5, rec);
  ASSERT_EQ(probe.seen_power.size(), 5u);
  // Call 0: P_{-1} = P(X_0, q_{-1}) (uniform flow, greedy inputs); q_{-1} = the initial commands.
  model::WindFarmModel ref(p, {});
  const auto p0 = ref.outputs(ref.initial_state(), setup.initial_commands);
  EXPECT_EQ(probe.seen_power[0], p0.power);
  EXPECT_EQ(probe.seen_applied_ct[0], setup.initial_commands.ct_prime);
  EXPECT_EQ(probe.seen_t[0], 0.0);
  // Call k: P_{k-1}, the power of the step just completed, and q_{k-1}.
  for (std::size_t k = 1; k < 5; ++k) {
    EXPECT_EQ(probe.seen_t[k], static_cast<double>(k));
    EXPECT_EQ(probe.seen_applied_ct[k], probe.next.ct_prime);
    EXPECT_DOUBLE_EQ(probe.seen_power[k][0] + probe.seen_power[k][1], r.p_total_w[k - 1]);
  }
  EXPECT_TRUE(probe.saw_estimate);
  EXPECT_EQ(rec.n_rows(), 5u);
  EXPECT_EQ(rec.column_names().back(), "probe_signal");
  EXPECT_EQ(rec.row(0).back(), 42.0);
  EXPECT_GE(r.update_s[0], 0.0);
}

TEST(ClosedLoop, ObserverSeesEveryStepsStateAndClippedCommands) {
  const auto p = test_support::small_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = plant.initial_state();
  Probe probe;
  probe.next = model::TurbineCommands::uniform(2, 9.0, 0.1);  // C'_T above the bound 2.5
  harness::Estimator est("perfect");
  auto setup = setup_for(p);
  setup.bounds = {0.5, 2.5, -0.5, 0.5};
  io::TimeseriesRecorder rec(2, harness::extra_columns(probe));
  std::vector<long> ks;
  std::vector<double> times;
  std::vector<double> cts;
  const harness::StepObserver observer = [&](long k, const model::FlowState& s, const model::TurbineCommands& q) {
    ks.push_back(k);
    times.push_back(s.time_s);
    cts.push_back(q.ct_prime[0]);
  };
  harness::run_closed_loop(plant, state, probe, est, setup, 3, rec, {}, observer);
  EXPECT_EQ(ks, (std::vector<long>{1, 2, 3}));
  EXPECT_EQ(times, (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(cts, (std::vector<double>{2.5, 2.5, 2.5}));
}

TEST(ClosedLoop, NoEstimateUnlessAsked) {
  const auto p = test_support::small_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = plant.initial_state();
  Probe probe;
  probe.wants_estimate = false;
  harness::Estimator est("perfect");
  io::TimeseriesRecorder rec(2, harness::extra_columns(probe));
  harness::run_closed_loop(plant, state, probe, est, setup_for(p), 2, rec);
  EXPECT_FALSE(probe.saw_estimate);
}

TEST(ClosedLoop, HarnessClipsOutOfBoundsCommandsAndCountsThem) {
  const auto p = test_support::small_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = plant.initial_state();
  Probe probe;
  probe.next.ct_prime = {3.0, 0.1};
  probe.next.yaw = {1.0, -1.0};  // rad, beyond ±30 deg
  harness::Estimator est("perfect");
  io::TimeseriesRecorder rec(2, harness::extra_columns(probe));
  const auto r = harness::run_closed_loop(plant, state, probe, est, setup_for(p), 3, rec);
  EXPECT_EQ(r.violations_ct, 6);
  EXPECT_EQ(r.violations_yaw, 6);
  EXPECT_EQ(r.last_commands.ct_prime, (std::vector<double>{2.5, 0.5}));
  EXPECT_NEAR(r.max_abs_yaw_rad, 30.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(r.at_bound_yaw[0], 3);
  EXPECT_EQ(rec.row(2)[6], 2.5);  // CT_1 column holds the applied (clipped) value
}

TEST(ClosedLoop, NonFiniteOrMissingCommandsAreErrors) {
  const auto p = test_support::small_two_turbine_case();
  model::WindFarmModel plant(p, {});
  harness::Estimator est("perfect");
  {
    auto state = plant.initial_state();
    Probe probe;
    probe.next.ct_prime[1] = std::numeric_limits<double>::quiet_NaN();
    io::TimeseriesRecorder rec(2, harness::extra_columns(probe));
    EXPECT_THROW(harness::run_closed_loop(plant, state, probe, est, setup_for(p), 1, rec), NumericalError);
  }
  {
    auto state = plant.initial_state();
    Probe probe;
    probe.next = model::TurbineCommands::uniform(3, 2.0, 0.0);
    io::TimeseriesRecorder rec(2, harness::extra_columns(probe));
    EXPECT_THROW(harness::run_closed_loop(plant, state, probe, est, setup_for(p), 1, rec), ConfigError);
  }
}

TEST(ClosedLoop, AFailureInsideTheControllerIsReportedAtPlantTimeWithItsOrigin) {
  const auto p = test_support::small_two_turbine_case();
  model::WindFarmModel plant(p, {});
  harness::Estimator est("perfect");
  auto state = plant.initial_state();
  Probe probe;
  probe.fail_at = 3;
  io::TimeseriesRecorder rec(2, harness::extra_columns(probe));
  try {
    harness::run_closed_loop(plant, state, probe, est, setup_for(p), 10, rec);
    FAIL() << "no error";
  } catch (const NumericalError& e) {
    EXPECT_EQ(e.step(), 4);  // the plant step the controller was asked for
    EXPECT_DOUBLE_EQ(e.time_s(), 4 * p.dt);
    const std::string w = e.where();
    EXPECT_NE(w.find("controller probe"), std::string::npos) << w;
    EXPECT_NE(w.find("predicted step 1234"), std::string::npos) << w;
    EXPECT_NE(w.find("u[3][24]"), std::string::npos) << w;
    EXPECT_EQ(e.detail(), "a_P = 0");
  }
  EXPECT_EQ(rec.n_rows(), 3u);  // the steps before the failure stay recorded
}

TEST(Estimator, UnknownNameListsTheKnownOnes) {
  try {
    harness::Estimator e("perfekt");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("perfekt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("perfect"), std::string::npos);
  }
}

TEST(Registry, UnknownControllerListsEveryRegisteredOne) {
  try {
    (void)control::make_controller("gredy", control::Settings("gredy"));
    FAIL();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const auto& n : control::controller_names()) EXPECT_NE(msg.find(n), std::string::npos) << n;
    EXPECT_NE(msg.find("did you mean 'greedy'"), std::string::npos) << msg;
  }
}

TEST(Registry, UnknownOrMalformedControllerKeysAreRefused) {
  control::Settings s("greedy");
  s.set("ct_prim", "2");
  s.set("ct_prime", "two");
  try {
    (void)control::make_controller("greedy", s);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("greedy.ct_prim = 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("did you mean 'ct_prime'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("greedy.ct_prime = two"), std::string::npos) << msg;
  }
}

TEST(Metrics, GainSettlingAndRealTimeRatioOfAKnownSeries) {
  // P rises linearly from 100 to 200 over steps 1..100, then stays at 200; greedy stays 100.
  std::vector<double> p, g(300, 100.0), upd(300, 0.5);
  for (int k = 1; k <= 300; ++k) p.push_back(k <= 100 ? 100.0 + k : 200.0);
  harness::MetricsOptions o;
  const auto m = harness::compute_metrics(p, upd, g, o);
  EXPECT_DOUBLE_EQ(m.gain_pct, 100.0);
  // 2 % band of the gained 100 W: |P - 200| <= 2 from P = 198, i.e. step 98 on; k_s = 97.
  EXPECT_EQ(m.settling[0].k_s, 97);
  EXPECT_DOUBLE_EQ(m.settling[0].settle_s, 97.0);
  EXPECT_DOUBLE_EQ(m.settling[0].cumulative_update_s, 97 * 0.5);
  EXPECT_TRUE(m.settling[0].settled);
  EXPECT_DOUBLE_EQ(m.r_max, 0.5);
  EXPECT_DOUBLE_EQ(m.r_final, 0.5);
  EXPECT_DOUBLE_EQ(m.update_s_median, 0.5);
}

TEST(Metrics, ABandThatHasNotSettledHasNoSettlingTime) {
  // P rises from 100 to 200 over steps 1..100, then alternates 200 ± 10 to the end: P̄_final is
  // 200 and the last step is 10 W from it, outside the 2 % band (2 W) of the gained 100 W.
  std::vector<double> p, g(300, 100.0), upd(300, 0.5);
  for (int k = 1; k <= 300; ++k) p.push_back(k <= 100 ? 100.0 + k : 200.0 + (k % 2 ? -10.0 : 10.0));
  harness::MetricsOptions o;
  const auto m = harness::compute_metrics(p, upd, g, o);
  ASSERT_FALSE(m.settling[0].settled);
  EXPECT_EQ(m.settling[0].k_s, 300);  // the run's length, documented as such
  EXPECT_TRUE(std::isnan(m.settling[0].settle_s)) << m.settling[0].settle_s;  // not 300 s: no settling time
  EXPECT_TRUE(std::isnan(m.settling[0].cumulative_update_s)) << m.settling[0].cumulative_update_s;
  const auto j = harness::to_json(m);
  EXPECT_TRUE(j["settling"][0]["settle_s"].is_null()) << j["settling"][0].dump();
  EXPECT_TRUE(j["settling"][0]["cumulative_update_s_to_settle"].is_null());
  EXPECT_TRUE(j["settle_s"].is_null()) << j.dump();
  EXPECT_EQ(j["settling"][0]["settled"], false);
}

TEST(Metrics, VaryingUpdateTimesAveragingWindowsAndAnEvenCountMedian) {
  // dt = 2 s, K = 200. P_k = 100 + k up to k = 100, then 200 + 0.1 (k − 100); greedy 100.
  // Update times: 1 s for the first 10 calls, then 0.001 k s. Every expected number below is
  // worked out by hand from controllers.md §5's definitions.
  const double dt = 2.0;
  std::vector<double> p, g(200, 100.0), upd;
  for (int k = 1; k <= 200; ++k) {
    p.push_back(k <= 100 ? 100.0 + k : 200.0 + 0.1 * (k - 100));
    upd.push_back(k <= 10 ? 1.0 : 0.001 * k);
  }
  harness::MetricsOptions o;
  o.dt_s = dt;
  o.final_window_steps = 50;     // P̄_final = 200 + 0.1 · mean(51..100) = 207.55
  o.settle_average_steps = 10;   // P̃_j = mean of P_{j−9..j}
  o.extra_final_windows = {20};  // mean over 181..200 = 209.05
  const auto m = harness::compute_metrics(p, upd, g, o);
  EXPECT_NEAR(m.p_final_w, 207.55, 1e-12);
  EXPECT_NEAR(m.gain_pct, 107.55, 1e-10);
  ASSERT_EQ(m.gain_other_windows_pct.size(), 1u);
  EXPECT_EQ(m.gain_other_windows_pct[0].first, 20);
  EXPECT_NEAR(m.gain_other_windows_pct[0].second, 109.05, 1e-10);
  EXPECT_NEAR(m.gain_last_step_pct, 110.0, 1e-10);
  // 2 % band: |P̃_j − 207.55| <= 2.151; P̃_j = 200 + 0.1 (j − 104.5) for j > 110, so P̃_158 =
  // 205.35 is the last one outside: k_s = 158, C_settle = 10 + 0.001 Σ_{11..158} j = 22.506.
  EXPECT_EQ(m.settling[0].k_s, 158);
  EXPECT_DOUBLE_EQ(m.settling[0].settle_s, 316.0);
  EXPECT_NEAR(m.settling[0].cumulative_update_s, 22.506, 1e-10);
  // R_k = Σ_{j<=k} t_j / (k dt): 0.5 for k <= 10 (the maximum); R_50 = 11.22 / 100;
  // R_200 = 30.045 / 400.
  const auto r = harness::real_time_ratio(upd, dt);
  ASSERT_EQ(r.size(), 200u);
  EXPECT_NEAR(r[0], 0.5, 1e-15);
  EXPECT_NEAR(r[9], 0.5, 1e-15);
  EXPECT_NEAR(r[49], 0.1122, 1e-12);
  EXPECT_NEAR(r[199], 0.0751125, 1e-12);
  EXPECT_NEAR(m.r_max, 0.5, 1e-15);
  EXPECT_NEAR(m.r_final, 0.0751125, 1e-12);
  // 200 times: 190 of 0.011..0.200 s and ten of 1 s; the middle two are 0.110 and 0.111.
  EXPECT_NEAR(m.update_s_median, 0.1105, 1e-15);
  EXPECT_NEAR(m.update_s_mean, 30.045 / 200, 1e-15);
  EXPECT_EQ(m.update_s_max, 1.0);
  EXPECT_EQ(harness::median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(harness::median({5.0, 1.0, 3.0}), 3.0);
}
