// Warm starts of the horizon prediction (model/horizon.hpp): guesses change the Krylov work,
// never the result; a trajectory used as its own guess needs no iterations; the shifted guess
// (reference moved by the current offset) beats the plain one for a nearby input sequence; the
// adjoint sweep with a helper thread is the one-thread sweep.
#include <gtest/gtest.h>

#include "wflab/model/horizon.hpp"
#include "../../support/small_cases.hpp"

using namespace wflab;

namespace {
solver::SolverOptions gmres() {
  solver::SolverOptions o;
  o.linear_solver = solver::LinearSolverKind::gmres;
  return o;
}

struct Fixture {
  model::ModelParams p = test_support::small_two_turbine_case();
  model::FlowState x0;
  std::vector<model::TurbineCommands> q, q2;
  Fixture() {
    model::WindFarmModel m(p, gmres());
    x0 = m.initial_state();
    for (int k = 0; k < 300; ++k) m.step(x0, model::TurbineCommands::uniform(2, 2.0, 0.0));
    for (int j = 0; j < 40; ++j) {
      q.push_back({{2.0 - 0.01 * j, 2.0}, {0.004 * j, 0.0}});
      q2.push_back({{2.0 - 0.011 * j, 2.0 + 0.002 * j}, {0.0045 * j, -0.001 * j}});  // a nearby sequence
    }
  }
};
}  // namespace

TEST(HorizonWarmStart, OwnTrajectoryAsGuessNeedsNoIterationsAndGivesTheSameResult) {
  Fixture f;
  model::HorizonPredictor h(f.p, gmres());
  const double j_cold = h.simulate(f.x0, f.q, false);
  const auto traj = h.solutions();
  const long k0 = h.krylov_iterations();
  const double j_warm = h.simulate(f.x0, f.q, false, &traj, false);
  EXPECT_LE(h.krylov_iterations() - k0, 2 * static_cast<long>(f.q.size()) / 10);
  EXPECT_NEAR(j_warm, j_cold, 1e-11 * std::abs(j_cold));
  const long k1 = h.krylov_iterations();
  const double j_shift = h.simulate(f.x0, f.q, false, &traj, true);
  EXPECT_LE(h.krylov_iterations() - k1, 2 * static_cast<long>(f.q.size()) / 10);
  EXPECT_NEAR(j_shift, j_cold, 1e-11 * std::abs(j_cold));
}

TEST(HorizonWarmStart, ShiftedGuessOfANearbySequenceSavesIterationsAndKeepsTheResult) {
  // With SIMPLE, whose iteration count follows the initial residual (about 7 iterations a step
  // here). The default lsc_ilu0 needs about 3 a step from any of these guesses (measured: 117,
  // 114 and 114 over the 40 steps), so it cannot show what a guess saves.
  Fixture f;
  solver::SolverOptions simple = gmres();
  simple.krylov_preconditioner = solver::KrylovPreconditioner::simple;
  model::HorizonPredictor h(f.p, simple);
  h.simulate(f.x0, f.q, false);
  const auto ref = h.solutions();
  const long k0 = h.krylov_iterations();
  const double j_none = h.simulate(f.x0, f.q2, false);
  const long k1 = h.krylov_iterations();
  const double j_plain = h.simulate(f.x0, f.q2, false, &ref, false);
  const long k2 = h.krylov_iterations();
  const double j_shift = h.simulate(f.x0, f.q2, false, &ref, true);
  const long k3 = h.krylov_iterations();
  EXPECT_NEAR(j_plain, j_none, 1e-11 * std::abs(j_none));
  EXPECT_NEAR(j_shift, j_none, 1e-11 * std::abs(j_none));
  std::printf("Krylov iterations for %zu steps: previous step %ld, reference %ld, shifted reference %ld\n",
              f.q2.size(), k1 - k0, k2 - k1, k3 - k2);
  EXPECT_LT(k3 - k2, k2 - k1);
}

TEST(HorizonWarmStart, ExtrapolatedOffsetSavesIterationsWhenTheReferenceStartedAStepEarlier) {
  // AMPC-RTI's frozen call (issue 17): the same inputs, predicted from the plant state one step
  // later than the reference; the offset between the two trajectories changes smoothly.
  Fixture f;
  model::HorizonPredictor h(f.p, gmres());
  model::WindFarmModel m(f.p, gmres());
  auto xa = f.x0;  // in a transient: 5 steps after the front turbine was derated and yawed
  for (int s = 0; s < 5; ++s) m.step(xa, {{1.0, 2.0}, {0.3, 0.0}});
  h.simulate(xa, f.q, false);
  const auto ref = h.solutions();
  auto x1 = xa;
  m.step(x1, f.q.front());
  long k[2];
  double j[2];
  for (int on = 0; on < 2; ++on) {
    h.set_offset_extrapolation(on == 1);
    const long k0 = h.krylov_iterations();
    j[on] = h.simulate(x1, f.q, false, &ref, true);
    k[on] = h.krylov_iterations() - k0;
  }
  std::printf("Krylov iterations for %zu steps: shifted reference %ld, with the offset extrapolated %ld\n",
              f.q.size(), k[0], k[1]);
  EXPECT_LT(k[1], k[0]);
  EXPECT_NEAR(j[1], j[0], 1e-11 * std::abs(j[0]));
}

TEST(HorizonAdjoint, HelperThreadGivesTheSameGradientBitForBit) {
  // The ψ-independent terms assembled a few steps ahead on a second predictor's thread must give
  // exactly the sweep of one thread (the horizon is longer than the ring of slots).
  Fixture f;
  for (const bool author : {false, true}) {
    model::AdjointOptions o;
    o.author_indexing = author;
    model::HorizonPredictor alone(f.p, gmres()), main(f.p, gmres()), helper(f.p, gmres());
    std::vector<Eigen::VectorXd> g1, g2;
    alone.simulate(f.x0, f.q, true);
    alone.gradient(f.q, o, g1);
    main.simulate(f.x0, f.q, true);
    main.gradient(f.q, o, g2, &helper);
    ASSERT_EQ(g1.size(), f.q.size());
    ASSERT_EQ(g2.size(), g1.size());
    for (std::size_t j = 0; j < g1.size(); ++j) {
      ASSERT_GT(g1[j].norm(), 0.0) << "step " << j;
      EXPECT_EQ(g1[j], g2[j]) << "step " << j << (author ? " (author indexing)" : "");
    }
  }
}
