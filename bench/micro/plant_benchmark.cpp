// Google Benchmark of one plant step of the paper case and its parts (issue: plant speed).
//   build/bin/plant_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The paper case is spun up once with greedy inputs (6000 s, the paper's initial state); every
// benchmark then works from a copy of that state.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "support/paper_case.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/gmres_block_solver.hpp"
#include "wflab/solver/klu_solver.hpp"

using namespace wflab;
using solver::LinearSolverKind;

namespace {
const model::TurbineCommands& greedy() {
  static const auto c = model::TurbineCommands::uniform(9, 2.0, 0.0);
  return c;
}

// Greedy state of the paper case after `steps` steps from uniform flow (computed once).
const model::FlowState& paper_state(long steps) {
  static std::map<long, model::FlowState> cache;
  auto it = cache.find(steps);
  if (it != cache.end()) return it->second;
  model::WindFarmModel m(test_support::paper_params(), test_support::solver_options(LinearSolverKind::gmres));
  auto s = m.initial_state();
  for (long k = 0; k < steps; ++k) m.step(s, greedy());
  return cache.emplace(steps, std::move(s)).first->second;
}

void plant_step(benchmark::State& st, LinearSolverKind kind, long spin_up) {
  model::WindFarmModel m(test_support::paper_params(), test_support::solver_options(kind));
  auto s = paper_state(spin_up);
  long iters = 0;
  for (auto _ : st) {
    m.step(s, greedy());
    iters += m.last_solve_stats().iterations;
  }
  st.counters["krylov_it"] = benchmark::Counter(static_cast<double>(iters), benchmark::Counter::kAvgIterations);
}

void BM_PlantStep_Greedy_Gmres(benchmark::State& st) { plant_step(st, LinearSolverKind::gmres, 6000); }
void BM_PlantStep_Greedy_Klu(benchmark::State& st) { plant_step(st, LinearSolverKind::klu, 6000); }
void BM_PlantStep_Greedy_EigenLu(benchmark::State& st) { plant_step(st, LinearSolverKind::eigen_lu, 6000); }

// A fresh transient: the whole 6000 s spin-up from uniform flow, reported per step.
void BM_SpinUp6000_Gmres(benchmark::State& st) {
  model::WindFarmModel m(test_support::paper_params(), test_support::solver_options(LinearSolverKind::gmres));
  long iters = 0, solves_with_iterations = 0;
  for (auto _ : st) {
    auto s = m.initial_state();
    for (int k = 0; k < 6000; ++k) {
      m.step(s, greedy());
      iters += m.last_solve_stats().iterations;
      solves_with_iterations += m.last_solve_stats().iterations > 0;
    }
    benchmark::DoNotOptimize(s.u.data());
  }
  st.counters["krylov_it_per_step"] = static_cast<double>(iters) / (6000.0 * static_cast<double>(st.iterations()));
  st.counters["steps_iterating"] = static_cast<double>(solves_with_iterations) / static_cast<double>(st.iterations());
  st.counters["s_per_step"] = benchmark::Counter(6000.0 * static_cast<double>(st.iterations()),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Assemble(benchmark::State& st) {
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, test_support::solver_options(LinearSolverKind::klu));
  model::Discretization d(m.grid(), p, m.rotors());
  const auto& s = paper_state(6000);
  for (auto _ : st) {
    d.assemble(s.u, s.v, s.u, s.v, true, greedy());
    benchmark::DoNotOptimize(d.rhs().data());
  }
}

struct Assembled {
  std::unique_ptr<model::WindFarmModel> m;
  std::unique_ptr<model::Discretization> d;
};
Assembled assembled_greedy() {
  const auto p = test_support::paper_params();
  Assembled a;
  a.m = std::make_unique<model::WindFarmModel>(p, test_support::solver_options(LinearSolverKind::klu));
  a.d = std::make_unique<model::Discretization>(a.m->grid(), p, a.m->rotors());
  const auto& s = paper_state(6000);
  a.d->assemble(s.u, s.v, s.u, s.v, true, greedy());
  return a;
}

void klu_factor(benchmark::State& st, bool reuse_pivots) {
  auto a = assembled_greedy();
  solver::KluSolver klu(reuse_pivots);
  klu.analyze(a.d->matrix(), a.d->blocks());
  klu.factorize(a.d->matrix());
  for (auto _ : st) klu.factorize(a.d->matrix());
  st.counters["n"] = static_cast<double>(a.d->matrix().rows());
  st.counters["nnz"] = static_cast<double>(a.d->matrix().nonZeros());
}
void BM_KluFactor(benchmark::State& st) { klu_factor(st, false); }
void BM_KluRefactor(benchmark::State& st) { klu_factor(st, true); }

void BM_KluSolve(benchmark::State& st) {
  auto a = assembled_greedy();
  solver::KluSolver klu;
  klu.analyze(a.d->matrix(), a.d->blocks());
  klu.factorize(a.d->matrix());
  Eigen::VectorXd x(a.d->rhs().size());
  for (auto _ : st) {
    klu.solve(a.d->rhs(), x);
    benchmark::DoNotOptimize(x.data());
  }
}

void BM_GmresSetup(benchmark::State& st) {  // diagonal, Schur complement, its Cholesky
  auto a = assembled_greedy();
  solver::GmresBlockSolver g(test_support::solver_options(LinearSolverKind::gmres));
  g.analyze(a.d->matrix(), a.d->blocks());
  g.factorize(a.d->matrix());
  for (auto _ : st) g.build_preconditioner();
}

// GMRES solve from the greedy steady state, from a cold (zero) and from a warm (previous
// solution) initial guess.
void gmres_solve(benchmark::State& st, bool warm) {
  auto a = assembled_greedy();
  solver::GmresBlockSolver g(test_support::solver_options(LinearSolverKind::gmres));
  g.analyze(a.d->matrix(), a.d->blocks());
  g.factorize(a.d->matrix());
  const Eigen::VectorXd x0 = paper_state(6000).x;
  Eigen::VectorXd x(x0.size());
  for (auto _ : st) {
    if (warm) x = x0; else x.setZero();
    g.solve(a.d->rhs(), x);
  }
  st.counters["krylov_it"] = g.last_stats().iterations;
}
void BM_PreconditionerApply(benchmark::State& st) {
  auto a = assembled_greedy();
  solver::GmresBlockSolver g(test_support::solver_options(LinearSolverKind::gmres));
  g.analyze(a.d->matrix(), a.d->blocks());
  g.factorize(a.d->matrix());
  g.build_preconditioner();
  Eigen::VectorXd z(a.d->rhs().size());
  for (auto _ : st) {
    g.apply_preconditioner(a.d->rhs(), z);
    benchmark::DoNotOptimize(z.data());
  }
  st.counters["nnz_L"] = static_cast<double>(g.schur_factor_nonzeros());
}

void BM_SchurSolve(benchmark::State& st) {  // the Cholesky solve with S_ref inside every preconditioning
  auto a = assembled_greedy();
  solver::GmresBlockSolver g(test_support::solver_options(LinearSolverKind::gmres));
  g.analyze(a.d->matrix(), a.d->blocks());
  const Eigen::Index np = g.schur_matrix().rows();
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(np, 1.0, 2.0), x(np);
  for (auto _ : st) {
    g.schur_solve(b, x);
    benchmark::DoNotOptimize(x.data());
  }
  st.counters["nnz_L"] = static_cast<double>(g.schur_factor_nonzeros());
}

void BM_MatVec(benchmark::State& st) {
  auto a = assembled_greedy();
  Eigen::VectorXd y(a.d->rhs().size());
  for (auto _ : st) {
    y.noalias() = a.d->matrix() * a.d->rhs();
    benchmark::DoNotOptimize(y.data());
  }
}

void BM_MatVecTransposed(benchmark::State& st) {
  auto a = assembled_greedy();
  Eigen::VectorXd y(a.d->rhs().size());
  for (auto _ : st) {
    y.noalias() = a.d->matrix().transpose() * a.d->rhs();
    benchmark::DoNotOptimize(y.data());
  }
}

void BM_MatVecRowMajor(benchmark::State& st) {
  auto a = assembled_greedy();
  const Eigen::SparseMatrix<double, Eigen::RowMajor, int> r = a.d->matrix();
  Eigen::VectorXd y(a.d->rhs().size());
  for (auto _ : st) {
    y.noalias() = r * a.d->rhs();
    benchmark::DoNotOptimize(y.data());
  }
}

void BM_GmresSolve_Cold(benchmark::State& st) { gmres_solve(st, false); }
void BM_GmresSolve_Warm(benchmark::State& st) { gmres_solve(st, true); }

// Step time against grid size on the paper domain: nx x ny = 50x25 ... 400x200, from the state
// after 30 greedy steps (the wakes are forming: a transient, the hard case for the iterative path). The state is made once per grid
// with the fast path and shared by every backend and repetition.
const model::FlowState& scaling_state(const model::ModelParams& p) {
  static std::map<int, model::FlowState> cache;
  auto it = cache.find(p.nx);
  if (it != cache.end()) return it->second;
  model::WindFarmModel m(p, test_support::solver_options(LinearSolverKind::gmres));
  auto s = m.initial_state();
  for (int k = 0; k < 30; ++k) m.step(s, greedy());
  return cache.emplace(p.nx, std::move(s)).first->second;
}

void grid_scaling(benchmark::State& st, LinearSolverKind kind,
                  solver::KrylovPreconditioner pc = solver::KrylovPreconditioner::lsc_ilu0,
                  solver::SchurSolver schur = solver::SchurSolver::cholesky) {
  auto p = test_support::paper_params();
  p.nx = static_cast<int>(st.range(0));
  p.ny = static_cast<int>(st.range(0) / 2);
  auto options = test_support::solver_options(kind);
  options.krylov_preconditioner = pc;
  options.schur_solver = schur;
  model::WindFarmModel m(p, options);
  const model::FlowState& start = scaling_state(p);
  auto s = start;
  for (auto _ : st) {
    st.PauseTiming();
    s = start;  // every iteration is the same step
    st.ResumeTiming();
    m.step(s, greedy());
  }
  st.counters["n"] = m.grid().n();
  st.counters["krylov_it"] = m.last_solve_stats().iterations;
}
void BM_GridScaling_Gmres(benchmark::State& st) { grid_scaling(st, LinearSolverKind::gmres); }
void BM_GridScaling_GmresSimple(benchmark::State& st) {
  grid_scaling(st, LinearSolverKind::gmres, solver::KrylovPreconditioner::simple);
}
void BM_GridScaling_GmresAmg(benchmark::State& st) {
  grid_scaling(st, LinearSolverKind::gmres, solver::KrylovPreconditioner::lsc_ilu0, solver::SchurSolver::amg);
}
void BM_GridScaling_GmresSimpleAmg(benchmark::State& st) {
  grid_scaling(st, LinearSolverKind::gmres, solver::KrylovPreconditioner::simple, solver::SchurSolver::amg);
}
void BM_GridScaling_Klu(benchmark::State& st) { grid_scaling(st, LinearSolverKind::klu); }
}  // namespace

BENCHMARK(BM_PlantStep_Greedy_Gmres)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlantStep_Greedy_Klu)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlantStep_Greedy_EigenLu)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SpinUp6000_Gmres)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_Assemble)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KluFactor)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KluRefactor)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KluSolve)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GmresSetup)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PreconditionerApply)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MatVec)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MatVecTransposed)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MatVecRowMajor)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SchurSolve)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GmresSolve_Cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GmresSolve_Warm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_GridScaling_Gmres)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_GridScaling_GmresSimple)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_GridScaling_GmresAmg)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_GridScaling_GmresSimpleAmg)->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMillisecond)->MinTime(0.2);
BENCHMARK(BM_GridScaling_Klu)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->MinTime(0.2);

BENCHMARK_MAIN();
