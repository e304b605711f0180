// Google Benchmark of the model Jacobians and of the parts of one SFO sensitivity update
// (controllers.md §1.2, §1.6) at the greedy steady state of the paper case.
//   build/bin/linearization_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The paper case is spun up once (6000 greedy steps with the gmres backend, ~3 s); every
// benchmark works at that state.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <memory>

#include "support/paper_case.hpp"
#include "wflab/model/linearization.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/klu_solver.hpp"

using namespace wflab;
using solver::LinearSolverKind;

namespace {
const model::TurbineCommands& greedy() {
  static const auto c = model::TurbineCommands::uniform(9, 2.0, 0.0);
  return c;
}

const test_support::GreedySpinUp& paper() { return test_support::greedy_spin_up(); }

// A Linearization with K, B, C, D assembled at the greedy steady state.
std::unique_ptr<model::Linearization> linearized() {
  auto lin = std::make_unique<model::Linearization>(paper().model);
  lin->assemble_steady_linearization(paper().state, greedy());
  return lin;
}

void counters(benchmark::State& st, const model::Linearization& lin) {
  st.counters["n"] = lin.size();
  st.counters["nnz_K"] = static_cast<double>(lin.steady_jacobian().nonZeros());
}

// K, B, C and D: everything the SFO sensitivity needs from the model.
void BM_AssembleSteadyLinearization(benchmark::State& st) {
  auto lin = linearized();
  for (auto _ : st) {
    lin->assemble_steady_linearization(paper().state, greedy());
    benchmark::DoNotOptimize(lin->steady_jacobian().valuePtr());
  }
  counters(st, *lin);
}

void BM_AssembleSteadyJacobian(benchmark::State& st) {
  auto lin = linearized();
  for (auto _ : st) benchmark::DoNotOptimize(lin->assemble_steady_jacobian(paper().state, greedy()).valuePtr());
}

// 𝒜(X, q; Y) with Y ≠ X, as in the AMPC adjoint sweep.
void BM_AssembleStateMatrix(benchmark::State& st) {
  auto lin = linearized();
  const Eigen::VectorXd y = paper().state.x * 1.001;
  for (auto _ : st) benchmark::DoNotOptimize(lin->assemble_state_matrix(paper().state, greedy(), y).valuePtr());
}

void BM_AssembleInputMatrix(benchmark::State& st) {
  auto lin = linearized();
  for (auto _ : st) benchmark::DoNotOptimize(lin->assemble_input_matrix(paper().state, greedy()).valuePtr());
}

void BM_AssemblePowerJacobians(benchmark::State& st) {
  auto lin = linearized();
  for (auto _ : st) {
    lin->assemble_power_jacobians(paper().state, greedy());
    benchmark::DoNotOptimize(lin->power_state_jacobian().valuePtr());
  }
}

// KLU with K as the reference: symbolic analysis (AMD + BTF) and the full factorization that
// fixes the pivots.
void BM_KluAnalyzeK(benchmark::State& st) {
  auto lin = linearized();
  solver::KluSolver klu;
  for (auto _ : st) klu.analyze(lin->steady_jacobian(), {});
  counters(st, *lin);
}

// Numeric factorization of K per SFO update: refactor with the reference pivots (default) or a
// fresh klu_factor.
void klu_factorize(benchmark::State& st, bool reuse_pivots) {
  auto lin = linearized();
  solver::KluSolver klu(reuse_pivots);
  klu.analyze(lin->steady_jacobian(), {});
  for (auto _ : st) klu.factorize(lin->steady_jacobian());
}
void BM_KluRefactorK(benchmark::State& st) { klu_factorize(st, true); }
void BM_KluFactorK(benchmark::State& st) { klu_factorize(st, false); }

// K Z = [b_ct b_yaw]: one blocked solve with 18 right-hand sides (includes copying B into Z).
void BM_KluSolve18Rhs(benchmark::State& st) {
  auto lin = linearized();
  solver::KluSolver klu;
  klu.analyze(lin->steady_jacobian(), {});
  klu.factorize(lin->steady_jacobian());
  const Eigen::MatrixXd b = lin->input_matrix();
  Eigen::MatrixXd z(b.rows(), b.cols());
  for (auto _ : st) {
    z = b;
    klu.solve_in_place(z);
    benchmark::DoNotOptimize(z.data());
  }
}

// The same 18 right-hand sides with one solve() each.
void BM_KluSolve18RhsOneByOne(benchmark::State& st) {
  auto lin = linearized();
  solver::KluSolver klu;
  klu.analyze(lin->steady_jacobian(), {});
  klu.factorize(lin->steady_jacobian());
  const Eigen::MatrixXd b = lin->input_matrix();
  Eigen::VectorXd rhs(b.rows());
  Eigen::VectorXd z(b.rows());
  for (auto _ : st) {
    for (Eigen::Index j = 0; j < b.cols(); ++j) {
      rhs = b.col(j);
      klu.solve(rhs, z);
      benchmark::DoNotOptimize(z.data());
    }
  }
}

// Kᵀ w = Cᵀ 1 (the adjoint form of the update).
void BM_KluSolveTransposed(benchmark::State& st) {
  auto lin = linearized();
  solver::KluSolver klu;
  klu.analyze(lin->steady_jacobian(), {});
  klu.factorize(lin->steady_jacobian());
  const Eigen::VectorXd ct1 = lin->power_state_jacobian().transpose() * Eigen::VectorXd::Ones(9);
  Eigen::VectorXd w(ct1.size());
  for (auto _ : st) {
    klu.solve_transposed(ct1, w);
    benchmark::DoNotOptimize(w.data());
  }
}

// The model part of one SFO update (controllers.md §1.6) without gradient and projection:
// assemble K, B, C, D; refactor K; S = C K⁻¹ B + D (forward) or Sᵀ1 = Bᵀ K⁻ᵀ Cᵀ1 + Dᵀ1 (adjoint).
void BM_SfoSensitivityForward(benchmark::State& st) {
  auto lin = linearized();
  solver::KluSolver klu;
  klu.analyze(lin->steady_jacobian(), {});
  Eigen::MatrixXd z(lin->size(), 18);
  Eigen::MatrixXd s(9, 18);
  for (auto _ : st) {
    lin->assemble_steady_linearization(paper().state, greedy());
    klu.factorize(lin->steady_jacobian());
    z = lin->input_matrix();
    klu.solve_in_place(z);
    s.noalias() = lin->power_state_jacobian() * z;
    s += lin->power_input_jacobian();
    benchmark::DoNotOptimize(s.data());
  }
}

void BM_SfoSensitivityAdjoint(benchmark::State& st) {
  auto lin = linearized();
  solver::KluSolver klu;
  klu.analyze(lin->steady_jacobian(), {});
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(9);
  Eigen::VectorXd ct1(lin->size());
  Eigen::VectorXd w(lin->size());
  Eigen::VectorXd st1(18);
  for (auto _ : st) {
    lin->assemble_steady_linearization(paper().state, greedy());
    klu.factorize(lin->steady_jacobian());
    ct1.noalias() = lin->power_state_jacobian().transpose() * ones;
    klu.solve_transposed(ct1, w);
    st1.noalias() = lin->input_matrix().transpose() * w;
    st1.noalias() += lin->power_input_jacobian().transpose() * ones;
    benchmark::DoNotOptimize(st1.data());
  }
}
}  // namespace

BENCHMARK(BM_AssembleSteadyLinearization)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssembleSteadyJacobian)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssembleStateMatrix)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssembleInputMatrix)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AssemblePowerJacobians)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KluAnalyzeK)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KluRefactorK)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KluFactorK)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KluSolve18Rhs)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KluSolve18RhsOneByOne)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KluSolveTransposed)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SfoSensitivityForward)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SfoSensitivityAdjoint)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
