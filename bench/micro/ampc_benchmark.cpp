// One AMPC-RTI update of the paper case (N_p = N_c = 200, N_r = 1) from the greedy steady state:
// the median over the first updates of a closed loop (the plant step is not timed).
//   build/bin/ampc_benchmark --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include "support/paper_case.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/harness/closed_loop.hpp"

using namespace wflab;

namespace {
const model::FlowState& greedy_state() { return test_support::greedy_spin_up().state; }

void BM_AmpcRtiUpdate(benchmark::State& st) {
  const auto p = test_support::paper_params();
  control::Settings s("ampc_rti");
  s.set("threads", std::to_string(st.range(0)));
  s.set("krylov_rel_tol", "1e-" + std::to_string(st.range(1)));
  auto c = control::make_controller("ampc_rti", s);
  control::ControlSetup setup;
  setup.n_turbines = 9;
  setup.initial_commands = model::TurbineCommands::uniform(9, 2.0, 0.0);
  setup.model_params = p;
  setup.solver_options = test_support::solver_options(solver::LinearSolverKind::gmres);
  c->reset(setup);
  model::WindFarmModel plant(p, setup.solver_options);
  auto state = greedy_state();
  model::TurbineCommands prev = setup.initial_commands;
  auto out = plant.outputs(state, prev);
  long k = 0;
  for (auto _ : st) {
    control::Measurements m;
    m.k = k++;
    m.t_s = state.time_s;
    m.power_w = out.power;
    m.applied = &prev;
    m.flow_estimate = &state;
    auto q = c->update(m);
    st.PauseTiming();
    out = plant.step(state, q);
    prev = q;
    st.ResumeTiming();
  }
  const auto stats = c->stats();
  st.counters["trials_last"] = stats["trials"].get<double>();
}
}  // namespace

// Args: threads, prediction tolerance 1e-N (10: the default; 13: the plant's).
BENCHMARK(BM_AmpcRtiUpdate)->ArgNames({"threads", "tol_exp"})->Args({1, 10})->Args({2, 10})->Args({1, 13})->Args({2, 13})
    ->Iterations(10)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
