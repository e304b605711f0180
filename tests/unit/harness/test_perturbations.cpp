// The harness's robustness dimensions (issue 13): measurement noise on the powers the controller
// sees, actuator rate limits on the applied commands, model mismatch through the controller's
// ModelParams. None of them may touch the plant; switched off they change nothing, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "wflab/control/registry.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/model/grid.hpp"
#include "../../support/control_setup.hpp"
#include "../../support/small_cases.hpp"
#include "../../support/timeseries_column.hpp"

using namespace wflab;

namespace {

// Asks for commands that jump between the bounds every step; records what it was given.
class Jumper final : public control::Controller {
 public:
  std::vector<std::vector<double>> seen_power;
  std::vector<double> seen_applied_yaw;
  control::ControlSetup setup;
  std::string_view name() const override { return "jumper"; }
  void reset(const control::ControlSetup& s) override { setup = s; }
  model::TurbineCommands update(const control::Measurements& m) override {
    seen_power.emplace_back(m.power_w.begin(), m.power_w.end());
    seen_applied_yaw.push_back(m.applied->yaw[0]);
    const bool up = m.k % 20 < 10;
    return model::TurbineCommands::uniform(2, up ? 2.5 : 0.5, (up ? 30.0 : -30.0) * std::numbers::pi / 180.0);
  }
  nlohmann::json config_json() const override { return {}; }
};

control::ControlSetup setup_for(const model::ModelParams& p) { return test_support::greedy_setup_for(p); }

struct JumperRun {
  harness::ClosedLoopRecord rec;
  io::TimeseriesRecorder ts{2};
  std::vector<std::vector<double>> seen_power;
  std::vector<double> seen_applied_yaw;
};

JumperRun run_jumper(const harness::Perturbations& perturb, long steps = 40) {
  const auto p = test_support::small_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = plant.initial_state();
  Jumper c;
  harness::Estimator est("perfect");
  JumperRun r;
  r.ts = io::TimeseriesRecorder(2, harness::extra_columns(c, 2, perturb));
  c.reset(setup_for(p));
  r.rec = harness::run_closed_loop(plant, state, c, est, setup_for(p), steps, r.ts, {}, {}, perturb);
  r.seen_power = c.seen_power;
  r.seen_applied_yaw = c.seen_applied_yaw;
  return r;
}

using test_support::column;

harness::RunRequest sfo_request(long steps) {
  harness::RunRequest r;
  r.config.model = test_support::small_two_turbine_case();
  r.config.name = "small";
  r.controller_name = "sfo";
  r.steps = steps;
  return r;
}

harness::RunResult run_sfo(const harness::RunRequest& r) {
  auto c = control::make_controller("sfo", control::Settings("sfo"));
  return harness::run_case(r, *c);
}

void expect_same_rows(const io::TimeseriesRecorder& a, const io::TimeseriesRecorder& b) {
  ASSERT_EQ(a.n_rows(), b.n_rows());
  const auto names = a.column_names();
  for (std::size_t k = 0; k < a.n_rows(); ++k)
    for (std::size_t c = 0; c < names.size(); ++c)
      if (names[c] != "update_s") {
        ASSERT_EQ(a.row(k)[c], b.row(k)[c]) << names[c] << " at row " << k;
      }
}
}  // namespace

TEST(Perturbations, ZeroNoiseNoLimitNoMismatchIsBitIdenticalToAPlainRun) {
  const auto plain = run_sfo(sfo_request(30));
  auto r = sfo_request(30);
  r.perturb.power_noise_rel_sigma = 0.0;
  r.perturb.noise_seed = 99;
  r.perturb.yaw_rate_deg_s = 0.0;
  r.perturb.ct_rate_per_step = 0.0;
  r.controller_model = r.config.model;  // "mismatch" with equal parameters
  const auto same = run_sfo(r);
  EXPECT_EQ(plain.timeseries.column_names(), same.timeseries.column_names());
  expect_same_rows(plain.timeseries, same.timeseries);
  EXPECT_EQ(plain.summary.metrics->against_greedy.gain_pct, same.summary.metrics->against_greedy.gain_pct);
  // and SFO does move the yaw in these 30 steps, so the comparison is not of two idle runs
  EXPECT_GT(plain.summary.bounds.max_abs_yaw_deg, 0.1);
}

TEST(Perturbations, YawAndCtRateLimitsAreNeverExceededInTheAppliedCommands) {
  harness::Perturbations p;
  p.yaw_rate_deg_s = 0.3;
  p.ct_rate_per_step = 0.05;
  const JumperRun r = run_jumper(p, 60);
  const double dt = 1.0;
  for (int t = 1; t <= 2; ++t) {
    const auto yaw = column(r.ts, "yaw_" + std::to_string(t) + "_deg");
    const auto ct = column(r.ts, "CT_" + std::to_string(t));
    const auto yaw_req = column(r.ts, "yaw_req_" + std::to_string(t) + "_deg");
    const auto ct_req = column(r.ts, "ct_req_" + std::to_string(t));
    double prev_yaw = 0.0, prev_ct = 2.0, max_dyaw = 0, max_dct = 0;
    for (std::size_t k = 0; k < yaw.size(); ++k) {
      max_dyaw = std::max(max_dyaw, std::abs(yaw[k] - prev_yaw));
      max_dct = std::max(max_dct, std::abs(ct[k] - prev_ct));
      prev_yaw = yaw[k], prev_ct = ct[k];
      EXPECT_NEAR(std::abs(yaw_req[k]), 30.0, 1e-12);  // the requests are recorded as asked (on the bounds)
      EXPECT_TRUE(ct_req[k] == 2.5 || ct_req[k] == 0.5);
    }
    EXPECT_LE(max_dyaw, 0.3 * dt + 1e-9);
    EXPECT_LE(max_dct, 0.05 + 1e-12);
    EXPECT_NEAR(max_dyaw, 0.3 * dt, 1e-9);  // the limit is what binds
    EXPECT_NEAR(max_dct, 0.05, 1e-12);
  }
  // The controller is told the applied yaw, not the one it asked for.
  EXPECT_NEAR(r.seen_applied_yaw[2] * 180.0 / std::numbers::pi, 0.6, 1e-9);
  EXPECT_NEAR(r.rec.max_abs_yaw_rad * 180.0 / std::numbers::pi, 0.3 * 10, 1e-9);  // 10 steps up before turning
}

TEST(Perturbations, NoiseIsSeededOnlyInWhatTheControllerSeesAndHasTheGivenSigma) {
  harness::Perturbations p;
  p.power_noise_rel_sigma = 0.05;
  p.noise_seed = 7;
  const JumperRun clean = run_jumper({}, 200);
  const JumperRun a = run_jumper(p, 200);
  const JumperRun b = run_jumper(p, 200);
  p.noise_seed = 8;
  const JumperRun c = run_jumper(p, 200);
  // The plant is untouched (the jumper ignores its measurements, so the inputs are the same).
  EXPECT_EQ(clean.rec.p_total_w, a.rec.p_total_w);
  // Same seed, same noise; another seed, other noise.
  EXPECT_EQ(a.seen_power, b.seen_power);
  EXPECT_NE(a.seen_power, c.seen_power);
  // The relative error of what the controller saw is N(0, 0.05^2): 400 samples.
  double s = 0, s2 = 0;
  int n = 0;
  for (std::size_t k = 0; k < a.seen_power.size(); ++k)
    for (std::size_t t = 0; t < 2; ++t) {
      const double e = a.seen_power[k][t] / clean.seen_power[k][t] - 1.0;
      s += e, s2 += e * e, ++n;
    }
  const double mean = s / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 0.2 * 0.05);
  // The measured total is recorded beside the true one.
  const auto measured = column(a.ts, "P_measured_total_W");
  EXPECT_DOUBLE_EQ(measured[5], a.seen_power[6][0] + a.seen_power[6][1]);
}

TEST(Perturbations, MismatchedControllerModelGoesToTheControllerNotThePlant) {
  auto r = sfo_request(20);
  const auto plain = run_sfo(r);
  r.controller_model = r.config.model;
  r.controller_model->force_scale *= 1.1;
  const auto mis = run_sfo(r);
  EXPECT_EQ(mis.summary.case_doc, plain.summary.case_doc);  // the plant's case is the same
  EXPECT_DOUBLE_EQ(mis.summary.robustness.controller_model.value().force_scale, 1.9 * 1.1);
  // SFO's gradient comes from its own model: other commands, so other plant powers.
  EXPECT_NE(column(mis.timeseries, "yaw_1_deg"), column(plain.timeseries, "yaw_1_deg"));

  auto bad = sfo_request(2);
  bad.controller_model = bad.config.model;
  bad.controller_model->length_x += 100;
  try {
    (void)run_sfo(bad);
    FAIL() << "a controller model of another domain must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("domain lengths"), std::string::npos) << e.what();
  }
}

TEST(Perturbations, EstimateOnAnotherGridInterpolatesLinearFieldsExactly) {
  const auto p = test_support::small_two_turbine_case();  // 30 x 16
  auto c = p;
  c.nx = 45, c.ny = 21;
  model::WindFarmModel plant(p, {});
  model::FlowState s = plant.initial_state();
  const model::Grid g(p.length_x, p.length_y, p.nx, p.ny);
  for (int i = 1; i <= p.nx; ++i)
    for (int j = 1; j <= p.ny; ++j) {
      const auto k = static_cast<std::size_t>(g.field(i, j));
      s.u[k] = 8.0 + 0.001 * g.x(i) - 0.002 * g.y(j);
      s.v[k] = 0.5 - 0.0003 * g.y(j);
      s.p[k] = 0.01 * g.x(i) + 0.02 * g.y(j);
    }
  s.time_s = 123.0;
  harness::Estimator est("perfect");
  est.resample_to(p, c, {});
  ASSERT_TRUE(est.resamples());
  const auto& e = est.estimate(s);
  ASSERT_EQ(e.nx, 45);
  ASSERT_EQ(e.ny, 21);
  EXPECT_EQ(e.time_s, 123.0);
  const model::Grid gc(c.length_x, c.length_y, c.nx, c.ny);
  EXPECT_EQ(e.x.size(), gc.n());
  for (int i = 1; i <= c.nx; ++i)
    for (int j = 1; j <= c.ny; ++j) {
      const auto k = static_cast<std::size_t>(gc.field(i, j));
      ASSERT_NEAR(e.u[k], 8.0 + 0.001 * gc.x(i) - 0.002 * gc.y(j), 1e-12) << i << "," << j;
      ASSERT_NEAR(e.v[k], 0.5 - 0.0003 * gc.y(j), 1e-12);
      ASSERT_NEAR(e.p[k], 0.01 * gc.x(i) + 0.02 * gc.y(j), 1e-10);
    }
}

TEST(Perturbations, ControllerOnACoarserGridRunsAgainstTheFinePlant) {
  auto r = sfo_request(20);
  r.controller_model = r.config.model;
  r.controller_model->nx = 24;
  r.controller_model->ny = 13;
  const auto res = run_sfo(r);
  EXPECT_TRUE(res.summary.robustness.controller_model.value().estimate_resampled);
  EXPECT_EQ(res.summary.case_doc["domain"]["nx"], 30);  // the plant keeps its grid
  EXPECT_TRUE(std::isfinite(res.summary.metrics.value().against_greedy.gain_pct));
  EXPECT_GT(res.summary.bounds.max_abs_yaw_deg, 0.0);  // SFO acted on its coarse gradient
}
