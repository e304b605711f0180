// model::DerivativeTerms::wfsim_linear(): the steady Jacobian K without the derivative terms that
// WFSim's "Linearversion" leaves out (docs/optimum.md). One test per term: K_exact − K_without
// equals that term and nothing else, the term computed independently by central differences of
// the plant's own assembly (E(X)X and b(X, q) of model::Discretization), at a developed, perturbed
// flow away from the kinks (as tests/physics/test_linearization.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "wflab/control/settings.hpp"
#include "wflab/control/sfo.hpp"
#include "../support/paper_case.hpp"
#include "../support/small_cases.hpp"
#include "wflab/model/discretization.hpp"
#include "wflab/model/linearization.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;
using model::DerivativeTerms;
using model::FlowState;
using model::TurbineCommands;

namespace {
constexpr double kEps = 1e-6;
constexpr double kTol = 1e-6;

model::ModelParams small_case(double v_inf) {
  model::ModelParams p = test_support::three_turbine_jacobian_case();
  p.v_inf = v_inf;
  return p;
}

solver::SolverOptions klu() { return test_support::solver_options(solver::LinearSolverKind::klu); }

const TurbineCommands kQ{{2.0, 1.6, 1.2}, {0.26, -0.17, 0.1}};

double rel_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(b.norm(), std::numeric_limits<double>::min());
}

// A developed flow (150 steps), perturbed so that no kink is within the difference step.
class WfsimLinear : public ::testing::Test {
 protected:
  WfsimLinear() : params_(small_case(0.0)), model_(params_, klu()), rng_(77) {
    FlowState s = model_.initial_state();
    for (int k = 0; k < 150; ++k) model_.step(s, kQ);
    x_ = s.x + 0.05 * random_vector(s.x.size());
    at_ = model_.state_from_vector(x_);
  }
  Eigen::VectorXd random_vector(Eigen::Index n) {
    std::normal_distribution<double> normal;
    Eigen::VectorXd d(n);
    for (auto& e : d) e = normal(rng_);
    return d;
  }
  // K with `terms` at the test point.
  Eigen::MatrixXd k(const DerivativeTerms& terms) {
    model::Linearization lin(model_, terms);
    return Eigen::MatrixXd(lin.assemble_steady_jacobian(at_, kQ));
  }
  // E(X)X (no time term) and b(X, q) of a Discretization of `p`, at X.
  static Eigen::VectorXd ex(const model::WindFarmModel& m, const model::ModelParams& p, const Eigen::VectorXd& x) {
    model::Discretization d(m.grid(), p, m.rotors());
    const FlowState s = m.state_from_vector(x);
    d.assemble(s.u, s.v, s.u, s.v, false, kQ);
    return d.matrix() * x;
  }
  static Eigen::VectorXd b(const model::WindFarmModel& m, const Eigen::VectorXd& x) {
    model::Discretization d(m.grid(), m.params(), m.rotors());
    const FlowState s = m.state_from_vector(x);
    d.assemble(s.u, s.v, s.u, s.v, false, kQ);
    return d.rhs();
  }
  template <class F>
  Eigen::VectorXd fd(F f, const Eigen::VectorXd& d) const {
    return (f(x_ + kEps * d) - f(x_ - kEps * d)) / (2 * kEps);
  }
  // Rows of the turbine forcing: S_x on the rotor u cells, S_y on the v cells i_t..i_t+2.
  std::vector<int> forcing_rows(bool lateral) const {
    std::vector<int> rows;
    const auto& g = model_.grid();
    for (const auto& c : model_.rotors()) {
      if (!lateral)
        for (int j = c.j_lo; j <= c.j_hi; ++j) rows.push_back(g.u_unknown(c.column, j));
      else
        for (int i = c.column; i <= c.column + 2; ++i)
          for (int j = c.j_lo + 1; j <= c.j_hi; ++j) rows.push_back(g.v_unknown(i, j));
    }
    return rows;
  }
  static Eigen::VectorXd only_rows(const Eigen::VectorXd& v, const std::vector<int>& rows) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(v.size());
    for (int r : rows) out[r] = v[r];
    return out;
  }

  model::ModelParams params_;
  model::WindFarmModel model_;
  std::mt19937 rng_;
  Eigen::VectorXd x_;
  FlowState at_;
};

}  // namespace

TEST_F(WfsimLinear, DroppingTheMixingLengthGradientRemovesExactlyIt) {
  DerivativeTerms t;
  t.mixing_length_gradient = false;
  const Eigen::MatrixXd dk = k(DerivativeTerms::exact()) - k(t);
  // Independent: d/dX of E(X)X with the case's mixing length minus with none (lm_slope = 0; the
  // convective fluxes do not depend on it), less the frozen coefficients (E_ℓ − E_0)(X).
  model::ModelParams p0 = params_;
  p0.lm_slope = 0.0;
  for (int r = 0; r < 3; ++r) {
    const Eigen::VectorXd d = random_vector(x_.size());
    model::Discretization dl(model_.grid(), params_, model_.rotors()), d0(model_.grid(), p0, model_.rotors());
    dl.assemble(at_.u, at_.v, at_.u, at_.v, false, kQ);
    d0.assemble(at_.u, at_.v, at_.u, at_.v, false, kQ);
    const Eigen::VectorXd e_diff_d = dl.matrix() * d - d0.matrix() * d;
    const Eigen::VectorXd term = fd([&](const Eigen::VectorXd& x) { return ex(model_, params_, x); }, d) -
                                 fd([&](const Eigen::VectorXd& x) { return ex(model_, p0, x); }, d) - e_diff_d;
    ASSERT_GT(term.norm(), 1e-6 * (k(DerivativeTerms::exact()) * d).norm()) << "the term is not there to drop";
    EXPECT_LT(rel_error(dk * d, term), kTol) << "direction " << r;
  }
}

TEST_F(WfsimLinear, DroppingTheAxialForcesLateralVelocityDerivativeRemovesExactlyIt) {
  DerivativeTerms t;
  t.forcing_x_lateral_velocity = false;
  const Eigen::MatrixXd dk = k(DerivativeTerms::exact()) - k(t);
  const int nu = model_.grid().nu(), nv = model_.grid().nv();
  for (int r = 0; r < 3; ++r) {
    Eigen::VectorXd d = random_vector(x_.size());
    Eigen::VectorXd dv = Eigen::VectorXd::Zero(d.size());
    dv.segment(nu, nv) = d.segment(nu, nv);  // move only the v unknowns
    const Eigen::VectorXd term =
        -only_rows(fd([&](const Eigen::VectorXd& x) { return b(model_, x); }, dv), forcing_rows(false));
    ASSERT_GT(term.norm(), 0.0);
    EXPECT_LT(rel_error(dk * d, term), kTol) << "direction " << r;
  }
}

TEST_F(WfsimLinear, DroppingTheLateralForcesStreamwiseVelocityDerivativeRemovesExactlyIt) {
  DerivativeTerms t;
  t.forcing_y_streamwise_velocity = false;
  const Eigen::MatrixXd dk = k(DerivativeTerms::exact()) - k(t);
  const int nu = model_.grid().nu();
  for (int r = 0; r < 3; ++r) {
    Eigen::VectorXd d = random_vector(x_.size());
    Eigen::VectorXd du = Eigen::VectorXd::Zero(d.size());
    du.head(nu) = d.head(nu);  // move only the u unknowns
    const Eigen::VectorXd term =
        -only_rows(fd([&](const Eigen::VectorXd& x) { return b(model_, x); }, du), forcing_rows(true));
    ASSERT_GT(term.norm(), 0.0);
    EXPECT_LT(rel_error(dk * d, term), kTol) << "direction " << r;
  }
}

TEST_F(WfsimLinear, WfsimLinearIsExactMinusTheThreeTermsAndKeepsThePattern) {
  const Eigen::MatrixXd exact = k(DerivativeTerms::exact());
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(exact.rows(), exact.cols());
  for (int term = 0; term < 3; ++term) {
    DerivativeTerms t;
    (term == 0 ? t.mixing_length_gradient : term == 1 ? t.forcing_x_lateral_velocity : t.forcing_y_streamwise_velocity) =
        false;
    sum += exact - k(t);
  }
  EXPECT_LT((exact - k(DerivativeTerms::wfsim_linear()) - sum).cwiseAbs().maxCoeff(), 1e-9 * exact.cwiseAbs().maxCoeff());
  model::Linearization a(model_), w(model_, DerivativeTerms::wfsim_linear());
  EXPECT_EQ(a.assemble_steady_jacobian(at_, kQ).nonZeros(), w.assemble_steady_jacobian(at_, kQ).nonZeros());
}

TEST(SfoSensitivitySetting, ReadsExactAndWfsimLinearAndRejectsOthers) {
  control::Settings s("sfo");
  s.set("sensitivity", "wfsim_linear");
  const control::Sfo sfo(s);
  s.finish();
  EXPECT_EQ(sfo.config_json()["sensitivity"].get<std::string>(), "wfsim_linear");
  control::Settings bad("sfo");
  bad.set("sensitivity", "linear");
  const control::Sfo sfo_bad(bad);
  try {
    bad.finish();
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensitivity"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("wfsim_linear"), std::string::npos);
  }
}
