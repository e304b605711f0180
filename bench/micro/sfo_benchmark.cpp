// Google Benchmark of one SFO update (controllers.md §1.6: assemble K, B, C, D in the
// controller's own model, factorize K, the sensitivity solves, gradient, projection) at the
// greedy steady state of the paper case, and of the KLU settings tried for K.
//   build/bin/sfo_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The paper case is spun up once (6000 greedy steps with the gmres backend, ~2 s).
//
// * BM_SfoUpdate/forward, /adjoint: relinearize_every = 1, a fresh linearisation every call.
// * BM_SfoUpdateAmortized/M: relinearize_every = M (the time per call averaged over M calls).
// * BM_SfoUpdateAdjointRefined/R: fresh linearisation every call, K factorized every R calls.
// * BM_RefactorK/<ordering>/<scaling>: the factorization of K alone with each KluOptions.
#include <benchmark/benchmark.h>

#include <memory>

#include "support/paper_case.hpp"
#include "wflab/control/sfo.hpp"
#include "wflab/model/linearization.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/klu_solver.hpp"

using namespace wflab;

namespace {
const test_support::GreedySpinUp& paper() { return test_support::greedy_spin_up(); }

control::ControlSetup setup() {
  control::ControlSetup s;
  s.n_turbines = 9;
  s.initial_commands = paper().greedy;
  s.model_params = test_support::paper_params();
  s.solver_options = test_support::solver_options(solver::LinearSolverKind::gmres);
  return s;
}

// The same measurements every call (greedy state), so every call does the same work.
void run_updates(benchmark::State& st, const control::SfoConfig& config) {
  control::Sfo sfo(config);
  sfo.reset(setup());
  control::Measurements m;
  m.power_w = paper().power;
  m.applied = &paper().greedy;
  m.flow_estimate = &paper().state;
  long solves = 0;
  for (auto _ : st) {
    auto q = sfo.update(m);
    benchmark::DoNotOptimize(q.yaw.data());
    solves += sfo.stats()["linear_solves"].get<long>();
  }
  st.counters["solves_per_call"] = benchmark::Counter(static_cast<double>(solves), benchmark::Counter::kAvgIterations);
}

void BM_SfoUpdate(benchmark::State& st, control::SensitivitySolve solve) {
  control::SfoConfig c;
  c.sensitivity_solve = solve;
  run_updates(st, c);
}

void BM_SfoUpdateAmortized(benchmark::State& st, control::SensitivitySolve solve) {
  control::SfoConfig c;
  c.sensitivity_solve = solve;
  c.relinearize_every = st.range(0);
  run_updates(st, c);
}

// Fresh K, B, C, D every call, but K factorized only every R-th call; in between the adjoint
// Kᵀλ = Cᵀ1 by refinement with the last factorization (model::AdjointRefinement). The same
// measurements every call, so the warm start is the exact previous λ: the best case.
void BM_SfoUpdateAdjointRefined(benchmark::State& st) {
  control::SfoConfig c;
  c.sensitivity_solve = control::SensitivitySolve::adjoint;
  c.adjoint_refactor_every = st.range(0);
  run_updates(st, c);
}

void BM_SfoUpdateSimplifiedOutputs(benchmark::State& st) {
  control::SfoConfig c;
  c.output_jacobian = model::OutputJacobian::simplified;
  run_updates(st, c);
}

void BM_RefactorK(benchmark::State& st, solver::KluOptions::Ordering ordering, solver::KluOptions::Scaling scaling) {
  model::Linearization lin(paper().model);
  lin.assemble_steady_linearization(paper().state, paper().greedy);
  solver::KluOptions o;
  o.ordering = ordering;
  o.scaling = scaling;
  solver::KluSolver klu(o);
  klu.analyze(lin.steady_jacobian(), {});
  for (auto _ : st) klu.factorize(lin.steady_jacobian());
}

void BM_Solve18RhsK(benchmark::State& st, solver::KluOptions::Ordering ordering) {
  model::Linearization lin(paper().model);
  lin.assemble_steady_linearization(paper().state, paper().greedy);
  solver::KluOptions o;
  o.ordering = ordering;
  o.scaling = solver::KluOptions::Scaling::none;
  solver::KluSolver klu(o);
  klu.analyze(lin.steady_jacobian(), {});
  klu.factorize(lin.steady_jacobian());
  const Eigen::MatrixXd b = lin.input_matrix();
  Eigen::MatrixXd z(b.rows(), b.cols());
  for (auto _ : st) {
    z = b;
    klu.solve_in_place(z);
    benchmark::DoNotOptimize(z.data());
  }
}
}  // namespace

using control::SensitivitySolve;
using Ordering = solver::KluOptions::Ordering;
using Scaling = solver::KluOptions::Scaling;
BENCHMARK_CAPTURE(BM_SfoUpdate, forward, SensitivitySolve::forward)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SfoUpdate, adjoint, SensitivitySolve::adjoint)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SfoUpdateAdjointRefined)->Arg(10)->Iterations(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SfoUpdateSimplifiedOutputs)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SfoUpdateAmortized, forward, SensitivitySolve::forward)->Arg(10)->Iterations(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SfoUpdateAmortized, adjoint, SensitivitySolve::adjoint)->Arg(10)->Iterations(200)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RefactorK, amd/max, Ordering::amd, Scaling::max)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RefactorK, amd/none, Ordering::amd, Scaling::none)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RefactorK, umfpack/max, Ordering::umfpack, Scaling::max)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RefactorK, umfpack/none, Ordering::umfpack, Scaling::none)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve18RhsK, amd, Ordering::amd)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Solve18RhsK, umfpack, Ordering::umfpack)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
