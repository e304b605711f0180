// The EnKF on the paper case's model against independent facts (issue 23's checks, estimation.md
// §6): no measurements and no noise is the open loop; a localisation length beyond the domain is
// no localisation; a converged ensemble without noise stays; an absent measurement leaves the
// analysis of the others as a filter that never had it; threads do not change a bit; the next
// step restores the continuity the analysis breaks (mass balance from the fields alone).
#include <gtest/gtest.h>

#include <cmath>

#include "../../support/paper_case.hpp"
#include "wflab/estimation/analysis.hpp"
#include "wflab/estimation/enkf.hpp"
#include "wflab/estimation/localization.hpp"
#include "wflab/estimation/open_loop.hpp"
#include "wflab/estimation/random.hpp"
#include "wflab/estimation/sensors.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;
using estimation::Enkf;
using estimation::EnkfSettings;

namespace {
solver::SolverOptions options() { return test_support::solver_options(solver::LinearSolverKind::gmres); }
const model::TurbineCommands kGreedy = model::TurbineCommands::uniform(9, 2.0, 0.0);

EnkfSettings quiet(int members) {  // no randomness at all
  EnkfSettings s;
  s.members = members;
  s.process_noise_u = s.process_noise_v = 0.0;
  s.initial_variance_u = s.initial_variance_v = 0.0;
  s.initial_inflow_sigma_ms = s.initial_inflow_sigma_deg = 0.0;
  s.inflow_walk_ms = s.inflow_walk_deg = 0.0;
  s.member_krylov_rel_tol = 1e-13;
  return s;
}

std::vector<estimation::Sensor> power_sensors(const model::WindFarmModel& m) {
  return estimation::make_sensors(estimation::MeasurementSettings{}, m);
}

// y of the greedy state (the plant), with the sensors' noise, all present.
estimation::Observation measure(const std::vector<estimation::Sensor>& sensors, const model::WindFarmModel& m,
                                const model::FlowState& s, std::uint64_t step) {
  estimation::Observation y;
  y.value.resize(static_cast<Eigen::Index>(sensors.size()));
  estimation::predict(sensors, m, s, kGreedy, y.value);
  for (std::size_t r = 0; r < sensors.size(); ++r) {
    estimation::NormalStream e(9, r, step, estimation::Purpose::measurement);
    y.value[static_cast<Eigen::Index>(r)] += sensors[r].sigma * e.next();
  }
  y.present.assign(sensors.size(), 1);
  return y;
}

// A start that is not the plant: uniform flow at 7 m/s (the twin experiment's), at the plant's step.
model::FlowState uniform_at(const model::WindFarmModel& m, double u, long step) {
  model::FlowState s = m.initial_state();
  std::fill(s.u.begin(), s.u.end(), u);
  s.x = m.gather(s);
  s.step = step;
  return s;
}

double rms_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

// Largest mass imbalance of an interior pressure cell from the u, v fields and the spacings alone
// (as FlowPhysics.MassIsConserved...: lateral faces weighted 2, spec §2.9).
double worst_mass_imbalance(const model::WindFarmModel& m, const model::FlowState& s) {
  const auto& g = m.grid();
  const auto at = [&](const std::vector<double>& f, int i, int j) { return f[static_cast<std::size_t>(g.field(i, j))]; };
  double worst = 0;
  for (int i = 2; i <= g.nx() - 2; ++i)
    for (int j = 3; j <= g.ny() - 2; ++j)
      worst = std::max(worst, std::abs(g.dy() * (at(s.u, i, j) - at(s.u, i + 1, j)) +
                                       2.0 * g.dx() * (at(s.v, i, j) - at(s.v, i, j + 1))));
  return worst;
}
}  // namespace

TEST(Enkf, WithoutMeasurementsOrNoiseFollowsTheOpenLoop) {
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, options());
  const auto x0 = uniform_at(m, 7.0, 6000);
  Enkf f(p, options(), quiet(6), {});
  estimation::OpenLoop ol(p, options());
  f.start(x0);
  ol.start(x0);
  const estimation::Observation none;
  for (int k = 0; k < 30; ++k) f.assimilate(kGreedy, none), ol.assimilate(kGreedy, none);
  EXPECT_LT(rms_difference(f.estimate().u, ol.estimate().u), 1e-12);
  EXPECT_LT(rms_difference(f.estimate().v, ol.estimate().v), 1e-12);
  EXPECT_GT(rms_difference(ol.estimate().u, x0.u), 0.1);  // the flow moved: wakes formed
}

TEST(Enkf, WithAnInitialSpreadAndNoMeasurementsStaysWithinItsSamplingErrorOfTheOpenLoop) {
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, options());
  const auto x0 = uniform_at(m, 7.0, 6000);
  auto s = quiet(20);
  // σ = 0.2 m/s on each member's inflow speed, its field moved with it (an offset of the field
  // alone does not last: the first solve projects it out against the fixed inflow).
  s.initial_inflow_sigma_ms = 0.2;
  Enkf f(p, options(), s, {});
  estimation::OpenLoop ol(p, options());
  f.start(x0);
  ol.start(x0);
  const estimation::Observation none;
  for (int k = 0; k < 30; ++k) f.assimilate(kGreedy, none), ol.assimilate(kGreedy, none);
  const double sampling = 0.2 / std::sqrt(20.0);
  EXPECT_LT(rms_difference(f.estimate().u, ol.estimate().u), 3 * sampling) << "sampling error " << sampling;
  // The members do differ: the test has a spread to average.
  EXPECT_GT(rms_difference(f.members()[0].u, f.members()[1].u), 0.05);
}

TEST(Enkf, ALocalisationLengthBeyondTheDomainEqualsNoLocalisation) {
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, options());
  const auto& plant = test_support::greedy_spin_up();
  const auto sensors = power_sensors(m);
  auto s = quiet(8);
  s.initial_variance_u = 0.1;
  s.initial_inflow_sigma_ms = 0.3;
  s.process_noise_u = 1e-3;
  auto off = s, far = s;
  off.localization_m = 0.0;
  far.localization_m = 1e8;  // ρ = 1 - O(1e-10) everywhere
  Enkf a(p, options(), off, sensors), b(p, options(), far, sensors);
  const auto x0 = uniform_at(m, 7.5, plant.state.step);
  a.start(x0);
  b.start(x0);
  const auto y = measure(sensors, plant.model, plant.state, 0);
  a.analyse(kGreedy, y);
  b.analyse(kGreedy, y);
  // Equal to 1e-6 of what the analysis changed (ρ = 1 - 7e-10 at the domain's size; the gain's
  // solve, with N = 8 members for 9 sensors, amplifies that to about 1e-7 of the change).
  for (std::size_t j = 0; j < a.members().size(); ++j) {
    const double change = rms_difference(a.members()[j].u, x0.u);
    EXPECT_LT(rms_difference(a.members()[j].u, b.members()[j].u), 1e-6 * change) << j;
    EXPECT_NEAR(a.inflow_speeds()[j], b.inflow_speeds()[j], 1e-6 * std::abs(a.inflow_speeds()[j] - 7.5)) << j;
  }
  EXPECT_GT(rms_difference(a.members()[0].u, x0.u), 0.01);  // the analysis moved the members
}

TEST(Enkf, AConvergedEnsembleWithoutNoiseIsLeftAsItIsByAnAnalysis) {
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, options());
  const auto& plant = test_support::greedy_spin_up();
  const auto sensors = power_sensors(m);
  const auto x0 = uniform_at(m, 7.0, plant.state.step);  // far from the plant: big innovations
  for (double r : {1.0, 1.025}) {
    auto s = quiet(6);
    s.inflation = r;
    Enkf f(p, options(), s, sensors);
    f.start(x0);
    const auto before = f.members();
    f.analyse(kGreedy, measure(sensors, plant.model, plant.state, 0));
    for (std::size_t j = 0; j < before.size(); ++j) EXPECT_LT(rms_difference(f.members()[j].u, before[j].u), 1e-12) << r;
    EXPECT_NEAR(f.inflow_speeds()[0], 7.0, 1e-12);
  }
  // Not vacuous: with a spread the same analysis moves the members.
  auto s = quiet(6);
  s.initial_variance_u = 0.1;
  Enkf f(p, options(), s, sensors);
  f.start(x0);
  const auto before = f.members();
  f.analyse(kGreedy, measure(sensors, plant.model, plant.state, 0));
  EXPECT_GT(rms_difference(f.members()[0].u, before[0].u), 1e-3);
}

TEST(Enkf, AnAbsentMeasurementLeavesTheAnalysisOfTheOthersAsAFilterWithoutThatSensor) {
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, options());
  const auto& plant = test_support::greedy_spin_up();
  const auto all = power_sensors(m);
  auto without = all;
  without.erase(without.begin() + 4);  // no sensor on T5
  auto s = quiet(8);
  s.initial_variance_u = 0.1;
  s.initial_inflow_sigma_ms = 0.3;
  Enkf a(p, options(), s, all), b(p, options(), s, without);
  const auto x0 = uniform_at(m, 7.5, plant.state.step);
  a.start(x0);
  b.start(x0);
  auto ya = measure(all, plant.model, plant.state, 0);
  ya.present[4] = 0;  // T5's sensor drops out
  ya.value[4] = 1e30;  // whatever is there must not be read
  auto yb = measure(without, plant.model, plant.state, 0);
  for (int r = 0; r < 8; ++r) yb.value[r] = ya.value[r < 4 ? r : r + 1];
  a.analyse(kGreedy, ya);
  b.analyse(kGreedy, yb);
  for (std::size_t j = 0; j < a.members().size(); ++j) {
    EXPECT_LT(rms_difference(a.members()[j].u, b.members()[j].u), 1e-10);
    EXPECT_NEAR(a.inflow_speeds()[j], b.inflow_speeds()[j], 1e-10);
  }
  EXPECT_GT(rms_difference(a.members()[0].u, x0.u), 0.01);
}

TEST(Enkf, IsBitIdenticalOnOneAndTwoThreadsAndAnotherSeedGivesAnotherEnsemble) {
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, options());
  const auto& plant = test_support::greedy_spin_up();
  const auto sensors = power_sensors(m);
  EnkfSettings s;  // the defaults: noise, spread, inflow estimation
  s.members = 6;
  auto two = s, seeded = s;
  two.threads = 2;
  seeded.seed = 2;
  Enkf a(p, options(), s, sensors), b(p, options(), two, sensors), c(p, options(), seeded, sensors);
  const auto x0 = uniform_at(m, 7.5, plant.state.step);
  for (auto* f : {&a, &b, &c}) f->start(x0);
  for (std::uint64_t k = 0; k < 4; ++k) {
    const auto y = measure(sensors, plant.model, plant.state, k);
    for (auto* f : {&a, &b, &c}) f->assimilate(kGreedy, y);
  }
  for (std::size_t j = 0; j < a.members().size(); ++j) {
    EXPECT_EQ(a.members()[j].u, b.members()[j].u) << j;
    EXPECT_EQ(a.members()[j].x, b.members()[j].x) << j;
    EXPECT_EQ(a.inflow_speeds()[j], b.inflow_speeds()[j]) << j;
  }
  EXPECT_GT(rms_difference(a.members()[0].u, c.members()[0].u), 1e-3);
}

TEST(Enkf, TheNextStepRestoresTheContinuityThatTheAnalysisBreaks) {
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, options());
  const auto& plant = test_support::greedy_spin_up();
  const auto sensors = power_sensors(m);
  auto s = quiet(6);
  s.initial_variance_u = 0.1;
  s.initial_inflow_sigma_ms = 0.3;
  Enkf f(p, options(), s, sensors);
  const auto x0 = uniform_at(m, 7.5, plant.state.step);
  f.start(x0);
  estimation::Observation none;
  none.value = Eigen::VectorXd::Zero(9);
  none.present.assign(9, 0);
  for (int k = 0; k < 20; ++k) f.assimilate(kGreedy, none);  // wakes form; nothing analysed
  const double scale = m.grid().dy() * p.u_inf;
  const double before = worst_mass_imbalance(m, f.members()[0]);
  f.analyse(kGreedy, measure(sensors, plant.model, plant.state, 0));  // u, v updated, p left
  const double analysed = worst_mass_imbalance(m, f.members()[0]);
  f.assimilate(kGreedy, none);  // the next step: a solve of the full system
  const double after = worst_mass_imbalance(m, f.members()[0]);
  EXPECT_LT(before, 1e-9 * scale);
  EXPECT_GT(analysed, 1e-4 * scale);  // the analysis broke it
  EXPECT_LT(after, 1e-9 * scale) << "analysed " << analysed / scale;

  // At the members' default tolerance (1e-5, docs/estimation.md) the next step restores it to
  // that tolerance: the continuity rows are part of the residual ||b - E x|| <= 1e-5 ||b||.
  auto loose = s;
  loose.member_krylov_rel_tol = EnkfSettings{}.member_krylov_rel_tol;
  Enkf g(p, options(), loose, sensors);
  g.start(x0);
  for (int k = 0; k < 20; ++k) g.assimilate(kGreedy, none);
  g.analyse(kGreedy, measure(sensors, plant.model, plant.state, 0));
  const double loose_analysed = worst_mass_imbalance(m, g.members()[0]);
  g.assimilate(kGreedy, none);
  const double loose_after = worst_mass_imbalance(m, g.members()[0]);
  // Measured: 0.118 dy u_inf after the analysis, 5.2e-5 dy u_inf after the step.
  EXPECT_GT(loose_analysed, 1e-4 * scale);
  EXPECT_LT(loose_after, 1e-3 * loose_analysed) << loose_after / scale << " after " << loose_analysed / scale;
  EXPECT_LT(loose_after, 2e-4 * scale);
}

TEST(Enkf, ItsMemberWiseAnalysisEqualsTheDenseMatrixFormOfAnalysisHpp) {
  // The filter forms the gain from sums over the members, row by row, with no n x N copy of the
  // ensemble; analysis.hpp's enkf_analysis and inflate_rows (checked entry by entry and against
  // the Kalman filter in test_analysis) do it on the dense matrices. The same analysis, written
  // out here as docs/estimation.md describes it: localisation, inflation scaled by ρ, the inflow
  // rows weighted by the mean of ρ_yy, perturbed observations keyed by (seed ^ FNV-1a(name), j, k).
  const auto p = test_support::paper_params();
  model::WindFarmModel m(p, options());
  const auto& plant = test_support::greedy_spin_up();
  const auto sensors = power_sensors(m);
  EnkfSettings s;  // the defaults: 131 m, inflation 1.025, the inflow estimated, noise
  s.members = 8;
  Enkf f(p, options(), s, sensors);
  f.start(uniform_at(m, 7.5, plant.state.step));
  estimation::Observation none;
  none.value = Eigen::VectorXd::Zero(9);
  none.present.assign(9, 0);
  const std::uint64_t k = 3;
  for (std::uint64_t i = 0; i < k; ++i) f.assimilate(kGreedy, none);  // a spread with wakes
  const int nvel = m.grid().nu() + m.grid().nv(), N = s.members, ns = 9;
  Eigen::MatrixXd X(nvel + 2, N), Y(ns, N), E(ns, N), rxy(nvel + 2, ns), ryy(ns, ns);
  const auto y = measure(sensors, plant.model, plant.state, 0);
  Eigen::VectorXd yj(ns), sigma(ns), px, py;
  for (int j = 0; j < N; ++j) {
    X.col(j).head(nvel) = f.members()[j].x.head(nvel);
    X(nvel, j) = f.inflow_speeds()[j];
    X(nvel + 1, j) = f.inflow_directions()[j];
    estimation::predict(sensors, m, f.members()[j], kGreedy, yj);
    Y.col(j) = yj;
  }
  for (int r = 0; r < ns; ++r) {
    std::uint64_t h = 1469598103934665603ULL;
    for (unsigned char c : sensors[r].name) h = (h ^ c) * 1099511628211ULL;
    for (int j = 0; j < N; ++j)
      E(r, j) = sensors[r].sigma * estimation::NormalStream(s.seed ^ h, j, k, estimation::Purpose::observation).next();
    sigma[r] = sensors[r].sigma;
  }
  estimation::velocity_unknown_positions(m, px, py);
  for (int r = 0; r < ns; ++r) {
    for (int i = 0; i < nvel; ++i)
      rxy(i, r) = estimation::gaspari_cohn(std::hypot(px[i] - sensors[r].x_m, py[i] - sensors[r].y_m), s.localization_m);
    for (int q = 0; q < ns; ++q)
      ryy(r, q) = estimation::gaspari_cohn(std::hypot(sensors[r].x_m - sensors[q].x_m, sensors[r].y_m - sensors[q].y_m),
                                           s.localization_m);
  }
  rxy.bottomRows(2).setConstant(ryy.mean());
  const double g = std::sqrt(s.inflation) - 1.0;
  Eigen::VectorXd factor = Eigen::VectorXd::Constant(nvel + 2, 1.0 + g);
  for (int i = 0; i < nvel; ++i) factor[i] = 1.0 + g * rxy.row(i).maxCoeff();
  estimation::inflate_rows(X, factor);
  estimation::enkf_analysis(X, Y, y.value, sigma, E, &rxy, &ryy);

  std::vector<Eigen::VectorXd> before;
  for (const auto& mem : f.members()) before.push_back(mem.x);
  f.analyse(kGreedy, y);
  double change = 0;
  for (int j = 0; j < N; ++j) {
    const auto& x = f.members()[j].x;
    change = std::max(change, (x.head(nvel) - before[j].head(nvel)).cwiseAbs().maxCoeff());
    EXPECT_LT((x.head(nvel) - X.col(j).head(nvel)).cwiseAbs().maxCoeff(), 1e-10) << j;
    EXPECT_NEAR(f.inflow_speeds()[j], X(nvel, j), 1e-11) << j;
    EXPECT_NEAR(f.inflow_directions()[j], X(nvel + 1, j), 1e-13) << j;
    EXPECT_EQ(x.tail(x.size() - nvel), before[j].tail(x.size() - nvel)) << "p is not analysed";
  }
  EXPECT_GT(change, 0.01);  // the analysis did change the members
}
