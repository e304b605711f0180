// Google Benchmark of one ESC update (controllers.md §3.2) for the paper's 9 turbines.
//   build/bin/esc_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Target: <= 1 µs. Esc::step is the loop itself (allocation-free); Esc::update is what the harness
// calls through the Controller interface, which returns the commands by value (one copy).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "wflab/control/esc.hpp"

using namespace wflab;

namespace {

struct Fixture {
  control::Esc esc{control::EscConfig{}};
  std::vector<double> power = std::vector<double>(9, 1.0e6);
  model::TurbineCommands applied = model::TurbineCommands::uniform(9, 2.0, 0.0);
  long k = 0;
  Fixture() {
    control::ControlSetup setup;
    setup.n_turbines = 9;
    setup.initial_commands = applied;
    esc.reset(setup);
  }
  // A power signal that changes every call, so the filters see real numbers.
  control::Measurements next() {
    power[static_cast<std::size_t>(k % 9)] = 1.0e6 + 1.0e4 * std::sin(0.013 * static_cast<double>(k));
    return {k, static_cast<double>(k), power, &applied, nullptr};
  }
};

void BM_EscStep(benchmark::State& st) {
  Fixture f;
  for (auto _ : st) {
    const auto& q = f.esc.step(f.next());
    benchmark::DoNotOptimize(q.yaw.data());
    ++f.k;
  }
}

void BM_EscUpdate(benchmark::State& st) {
  Fixture f;
  for (auto _ : st) {
    auto q = f.esc.update(f.next());
    benchmark::DoNotOptimize(q.yaw.data());
    ++f.k;
  }
}

}  // namespace

BENCHMARK(BM_EscStep);
BENCHMARK(BM_EscUpdate);
BENCHMARK_MAIN();
