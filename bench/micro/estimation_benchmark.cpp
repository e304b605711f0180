// Google Benchmark of the EnKF's step (issue 23's target: 50 members <= 10 ms a step on one core
// after a yaw step; two threads <= 0.6x one).
//   build/bin/estimation_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The paper case is spun up once with greedy inputs (6000 s); the ensemble starts from that state
// (WFObs's spreads and noise), the plant applies a yaw step of -20/-10/0 deg on the first row, and
// every iteration is one step of the plant's measurement, the analysis and the members' forecast
// (only the EnKF's step is timed). Counter `krylov_its`: the members' mean GMRES iterations a step.
#include <benchmark/benchmark.h>

#include <numbers>

#include "support/paper_case.hpp"
#include "wflab/estimation/enkf.hpp"
#include "wflab/estimation/random.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;

namespace {
void enkf_step(benchmark::State& st, int members, int threads, double tol) {
  const auto p = test_support::paper_params();
  const auto opt = test_support::solver_options(solver::LinearSolverKind::gmres);
  model::WindFarmModel plant(p, opt);
  model::FlowState truth = test_support::greedy_spin_up().state;
  auto q = model::TurbineCommands::uniform(9, 2.0, 0.0);
  const double d = std::numbers::pi / 180.0;
  q.yaw = {-20 * d, -10 * d, 0, 0, 0, 0, 0, 0, 0};
  const auto sensors = estimation::make_sensors(estimation::MeasurementSettings{}, plant);
  estimation::EnkfSettings s;
  s.members = members;
  s.threads = threads;
  s.member_krylov_rel_tol = tol;
  estimation::Enkf enkf(p, opt, s, sensors);
  enkf.start(truth);
  estimation::Observation y;
  y.value.resize(static_cast<Eigen::Index>(sensors.size()));
  y.present.assign(sensors.size(), 1);
  std::uint64_t k = 0;
  double its = 0;
  for (auto _ : st) {
    st.PauseTiming();
    estimation::predict(sensors, plant, truth, q, y.value);
    for (std::size_t r = 0; r < sensors.size(); ++r)
      y.value[static_cast<Eigen::Index>(r)] += sensors[r].sigma * estimation::NormalStream(3, r, k, estimation::Purpose::measurement).next();
    (void)plant.step(truth, q);
    ++k;
    st.ResumeTiming();
    enkf.assimilate(q, y);
    for (int i : enkf.krylov_iterations()) its += i;
  }
  st.counters["krylov_its"] = its / static_cast<double>(st.iterations()) / members;
}

}  // namespace

// The members' default tolerance (1e-5), then the former default 1e-9 and the plant's 1e-13.
BENCHMARK_CAPTURE(enkf_step, members50_threads1, 50, 1, 1e-5)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK_CAPTURE(enkf_step, members50_threads2, 50, 2, 1e-5)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK_CAPTURE(enkf_step, members50_threads1_tol9, 50, 1, 1e-9)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK_CAPTURE(enkf_step, members50_threads2_tol9, 50, 2, 1e-9)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK_CAPTURE(enkf_step, members50_threads1_tol13, 50, 1, 1e-13)->Unit(benchmark::kMillisecond)->Iterations(200);

BENCHMARK_MAIN();
