// The twin experiment of issue 23: plant and model identical, the inflow unknown to the
// estimator. The plant is at the greedy state at 8 m/s; the EnKF (WFObs's settings, power only)
// starts from uniform flow at 7 m/s. Checked against the plant's own fields, for three seeds: the
// inflow estimate comes within 0.1 m/s of 8 and stays there, and the domain RMSE of u falls below
// the open loop's from the same start (each seed; by a quarter on their mean). (The "RMSE below 10 % of its start within 400 s" is not
// asserted: the open loop with the exact inflow from uniform flow is itself at 13 % after 400 s,
// the wakes take that long to be advected through the domain; docs/estimation.md.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>

#include "../support/paper_case.hpp"
#include "wflab/estimation/enkf.hpp"
#include "wflab/estimation/open_loop.hpp"
#include "wflab/estimation/random.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;

namespace {
double rmse_u(const model::Grid& g, const model::FlowState& a, const model::FlowState& b) {
  double s = 0;
  int n = 0;
  for (int i = 3; i <= g.nx() - 1; ++i)
    for (int j = 2; j <= g.ny() - 1; ++j, ++n) {
      const auto f = static_cast<std::size_t>(g.field(i, j));
      s += (a.u[f] - b.u[f]) * (a.u[f] - b.u[f]);
    }
  return std::sqrt(s / n);
}
}  // namespace

TEST(EnkfTwin, PowerOnlyFindsTheInflowAndTheFlowFromAWrongUniformStart) {
  // Three realisations (the filter's seed and the sensors' noise both change): what the test
  // asserts has to hold for each of them, not for one lucky draw. Measured with the CLI over five
  // seeds (docs/estimation.md, the twin experiment): the RMSE at 600 s spreads from 0.35 to
  // 0.74 m/s between seeds, so a bound on one seed's RMSE would be a bound on that seed.
  const auto p = test_support::paper_params();
  const auto opt = test_support::solver_options(solver::LinearSolverKind::gmres);
  model::WindFarmModel plant(p, opt);
  const model::FlowState developed = test_support::greedy_spin_up().state;
  const auto q = model::TurbineCommands::uniform(9, 2.0, 0.0);
  model::FlowState x0 = plant.initial_state();
  std::fill(x0.u.begin(), x0.u.end(), 7.0);
  x0.x = plant.gather(x0);
  x0.step = developed.step;
  x0.time_s = developed.time_s;
  const auto sensors = estimation::make_sensors(estimation::MeasurementSettings{}, plant);  // power, σ = 2e4 W
  const double start = rmse_u(plant.grid(), x0, developed);
  double sum_e = 0, sum_o = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    model::FlowState truth = developed;
    estimation::EnkfSettings settings;
    settings.seed = seed;
    settings.threads = 2;  // bit-identical to one thread (tested elsewhere), and the test's time halves
    estimation::Enkf enkf(p, opt, settings, sensors);
    estimation::OpenLoop open(p, opt);
    enkf.start(x0);
    open.start(x0);
    estimation::Observation y;
    y.value.resize(9);
    y.present.assign(9, 1);
    double worst_inflow_after_400 = 0;
    for (int k = 1; k <= 600; ++k) {
      estimation::predict(sensors, plant, truth, q, y.value);
      for (int r = 0; r < 9; ++r)
        y.value[r] += sensors[static_cast<std::size_t>(r)].sigma *
                      estimation::NormalStream(4 + seed, static_cast<std::uint64_t>(r), static_cast<std::uint64_t>(k),
                                               estimation::Purpose::measurement)
                          .next();
      (void)plant.step(truth, q);
      enkf.assimilate(q, y);
      open.assimilate(q, y);
      if (k >= 400)
        worst_inflow_after_400 =
            std::max(worst_inflow_after_400, std::abs(std::hypot(enkf.inflow().u_ms, enkf.inflow().v_ms) - 8.0));
    }
    const double e = rmse_u(plant.grid(), enkf.estimate(), truth), o = rmse_u(plant.grid(), open.estimate(), truth);
    EXPECT_LT(worst_inflow_after_400, 0.1) << "seed " << seed;
    EXPECT_LT(e, o) << "seed " << seed << ": start " << start;  // every realisation beats the open loop
    EXPECT_NEAR(std::hypot(open.inflow().u_ms, open.inflow().v_ms), 7.0, 1e-12);  // the open loop cannot correct it
    std::printf("seed %llu: RMSE of u at 600 s %.3f m/s (open loop %.3f, start %.3f)\n",
                static_cast<unsigned long long>(seed), e, o, start);
    sum_e += e;
    sum_o += o;
  }
  EXPECT_LT(sum_e, 0.75 * sum_o) << "the mean over the seeds";
}
