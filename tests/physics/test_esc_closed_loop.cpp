// ESC in closed loop with the WFSim plant of the paper case (controllers.md §3.2, §4): from the
// greedy spin-up (6000 s), 3000 steps through the harness with the paper's settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "../support/paper_case.hpp"
#include "wflab/control/esc.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;

namespace {

constexpr std::size_t kN = 9;
constexpr long kSteps = 3000;

struct EscRun {
  harness::ClosedLoopRecord rec;
  std::vector<std::vector<double>> signals;  // per step, the ESC signals (config units)
  double greedy_power_w = 0;
  control::EscConfig config;
};

EscRun esc_run() {
  EscRun r;
  {
    const auto params = test_support::paper_params();
    const auto& spin = test_support::greedy_spin_up();  // X_spin, the shared fixture
    model::WindFarmModel plant(params, test_support::solver_options(solver::LinearSolverKind::gmres));
    auto state = spin.state;
    const auto& greedy = spin.greedy;
    r.greedy_power_w = plant.outputs(state, greedy).total_power();

    control::Esc esc(r.config);
    control::ControlSetup setup;
    setup.n_turbines = kN;
    setup.start_time_s = state.time_s;
    setup.initial_commands = greedy;
    setup.model_params = params;
    esc.reset(setup);
    harness::Estimator estimator("perfect");
    io::TimeseriesRecorder recorder(kN, harness::extra_columns(esc));
    r.rec = harness::run_closed_loop(plant, state, esc, estimator, setup, kSteps, recorder);
    const auto names = recorder.column_names();  // the signals follow update_s
    const std::size_t first =
        static_cast<std::size_t>(std::find(names.begin(), names.end(), "update_s") - names.begin()) + 1;
    for (std::size_t k = 0; k < recorder.n_rows(); ++k) {
      const auto row = recorder.row(k);
      r.signals.emplace_back(row.begin() + static_cast<std::ptrdiff_t>(first), row.end());
    }
  }
  return r;
}

// Signal columns: CT_hat 0..N-1, yaw_hat_deg N..2N-1, grad_CT 2N.., grad_yaw_per_deg 3N...
double sig(const EscRun& r, long k, std::size_t block, std::size_t i) {
  return r.signals[static_cast<std::size_t>(k)][block * kN + i];
}

}  // namespace

// One TEST: ctest runs every TEST in its own process, and all checks share one 4 s plant run.
TEST(EscClosedLoopLong, PaperSettingsFromGreedyState) {
  const EscRun r = esc_run();
  // The dithered commands stay inside the bounds: the harness never clips.
  EXPECT_EQ(r.rec.violations_ct, 0);
  EXPECT_EQ(r.rec.violations_yaw, 0);
  EXPECT_LE(r.rec.max_abs_yaw_rad, 30.0 * M_PI / 180.0);

  // The integrator (3.4): away from the clip, each estimate moves by k Σ ĝ, in config units
  // (deg, MW/deg), so its direction is the sign of the time-integrated gradient estimate.
  int yaw_moved = 0;
  for (std::size_t i = 0; i < kN; ++i) {
    double sum_yaw = 0, sum_ct = 0;
    bool ct_clipped = false;
    for (long k = 1; k < kSteps; ++k) {  // row 0 is after call 0 (ĝ = 0 there)
      sum_yaw += sig(r, k, 3, i);
      sum_ct += sig(r, k, 2, i);
      ct_clipped = ct_clipped || sig(r, k, 0, i) >= 2.5 - r.config.amp_ct;
    }
    const double d_yaw = sig(r, kSteps - 1, 1, i) - sig(r, 0, 1, i);
    EXPECT_NEAR(d_yaw, r.config.gain_yaw * sum_yaw, 1e-9) << "T" << i + 1;
    if (std::abs(d_yaw) > 1e-3) {
      EXPECT_EQ(std::signbit(d_yaw), std::signbit(sum_yaw)) << "T" << i + 1;
      ++yaw_moved;
    }
    const double d_ct = sig(r, kSteps - 1, 0, i) - sig(r, 0, 0, i);
    if (!ct_clipped) {
      EXPECT_NEAR(d_ct, r.config.gain_ct * sum_ct, 1e-9) << "T" << i + 1;
    }
    // §3.2: the turbine's own, almost instantaneous power gain dominates the C'_T estimate,
    // so every C'_T estimate climbs from 2 (and the front row reaches the 2.45 clip).
    EXPECT_GT(d_ct, 0.0) << "T" << i + 1;
  }
  EXPECT_GE(yaw_moved, 5);

  // Facts about the plant the loop should reflect: the outer front-row turbines T1 (y = 1158 m)
  // and T3 (y = 400 m) are mirror images about the farm's centre line, so their yaw estimates
  // move in opposite directions; the centre one (T2) hardly moves.
  const double y1 = sig(r, kSteps - 1, 1, 0), y2 = sig(r, kSteps - 1, 1, 1), y3 = sig(r, kSteps - 1, 1, 2);
  EXPECT_GT(y1, 0.05);
  EXPECT_LT(y3, -0.05);
  EXPECT_LT(std::abs(y2), 0.25 * std::min(std::abs(y1), std::abs(y3)));

  // ESC does not lose power against greedy while it explores (the first 1000 s gain ~0.5 %).
  const auto& p = r.rec.p_total_w;
  const double first = std::accumulate(p.begin(), p.begin() + 1000, 0.0) / 1000.0;
  const double all = std::accumulate(p.begin(), p.end(), 0.0) / static_cast<double>(p.size());
  EXPECT_GT(first, r.greedy_power_w);
  EXPECT_GT(all, r.greedy_power_w);
  // First step: q_0 = q_{-1} + zero-phase dither = greedy, so P_0 is the greedy power.
  EXPECT_NEAR(p.front(), r.greedy_power_w, 1e-9 * r.greedy_power_w);
}
