#include "wflab/model/sensitivity.hpp"

#include <cmath>
#include <vector>

#include "wflab/core/assert.hpp"
#include "wflab/model/turbine.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/klu_solver.hpp"

namespace wflab::model {

namespace {
solver::KluOptions sensitivity_klu_options() {
  solver::KluOptions o;
  o.reuse_pivots = true;
  o.ordering = solver::KluOptions::Ordering::umfpack;
  o.scaling = solver::KluOptions::Scaling::none;
  return o;
}
}  // namespace

SteadySensitivity::SteadySensitivity(const WindFarmModel& model, OutputJacobian output,
                                     const AdjointRefinement& refinement, const DerivativeTerms& terms)
    : lin_(model, terms),
      output_(output),
      rotors_(model.rotors()),
      klu_(std::make_unique<solver::KluSolver>(sensitivity_klu_options())),
      refinement_(refinement) {
  WFLAB_DEMAND(refinement_.refactor_every >= 1 && refinement_.max_steps >= 1);
  const Grid& g = model.grid();
  const int nt = lin_.num_turbines();
  for (int tb = 0; tb < nt; ++tb) {
    const ActuatorParams& a = model.discretization().actuator(static_cast<std::size_t>(tb));
    power_coefficient_.push_back(a.power_scale * 0.5 * a.rho * a.area());
  }
  std::vector<Eigen::Triplet<double, int>> t;
  for (int tb = 0; tb < nt; ++tb) {
    const RotorCells& c = rotors_[static_cast<std::size_t>(tb)];
    for (int j = c.j_lo; j <= c.j_hi; ++j) {
      const int r = g.u_unknown(c.column, j);
      WFLAB_DEMAND(r >= 0);
      rotor_u_unknowns_.push_back(r);
      t.emplace_back(tb, r, 1.0);
    }
  }
  c_simplified_.resize(nt, lin_.size());
  c_simplified_.setFromTriplets(t.begin(), t.end());
  c_simplified_.makeCompressed();
  d_simplified_ = Eigen::MatrixXd::Zero(nt, 2 * nt);
  z_.resize(lin_.size(), 2 * nt);
  s_.resize(nt, 2 * nt);
  rhs_.resize(lin_.size());
  lambda_.resize(lin_.size());
  residual_.resize(lin_.size());
  correction_.resize(lin_.size());
  stw_.resize(2 * nt);
}

SteadySensitivity::~SteadySensitivity() = default;

const solver::SparseMatrix& SteadySensitivity::output_state_jacobian() const noexcept {
  return output_ == OutputJacobian::exact ? lin_.power_state_jacobian() : c_simplified_;
}

const Eigen::MatrixXd& SteadySensitivity::output_input_jacobian() const noexcept {
  return output_ == OutputJacobian::exact ? lin_.power_input_jacobian() : d_simplified_;
}

void SteadySensitivity::assemble_simplified_outputs(const FlowState& at, const TurbineCommands& commands) {
  // Every (turbine, rotor cell) entry exists in the compressed pattern, so coeffRef only looks
  // it up (no insertion, no allocation).
  const int nt = lin_.num_turbines();
  std::size_t cell = 0;
  for (int tb = 0; tb < nt; ++tb) {
    const auto tt = static_cast<std::size_t>(tb);
    const RotorCells& c = rotors_[tt];
    double sum_u = 0.0;
    const std::size_t first = cell;
    for (int j = c.j_lo; j <= c.j_hi; ++j, ++cell) sum_u += at.x[rotor_u_unknowns_[cell]];
    const double n = c.count();
    const double ubar = sum_u / n;
    const double cg = std::cos(commands.yaw[tt]);
    const double cg3 = cg * cg * cg;
    const double ct = commands.ct_prime[tt];
    const double pc = power_coefficient_[tt];
    const double dp_du = 3.0 * pc * ct * ubar * ubar * cg3 / n;
    for (std::size_t k = first; k < cell; ++k) c_simplified_.coeffRef(tb, rotor_u_unknowns_[k]) = dp_du;
    d_simplified_(tb, tb) = pc * ubar * ubar * ubar * cg3;  // P̃ / C'_T
    d_simplified_(tb, nt + tb) = -3.0 * pc * ct * ubar * ubar * ubar * cg * cg * std::sin(commands.yaw[tt]);
  }
}

void SteadySensitivity::linearize(const FlowState& at, const TurbineCommands& commands) {
  WFLAB_DEMAND(at.x.size() == lin_.size());
  lin_.assemble_steady_linearization(at, commands);
  if (output_ == OutputJacobian::simplified) assemble_simplified_outputs(at, commands);
  linearized_ = false;
  current_factorized_ = false;
  thrust_linearized_ = false;
  forward_done_ = false;
  solves_ = 0;
  ++factor_age_;
  if (!analyzed_ || factor_age_ >= refinement_.refactor_every) factorize_current();
  linearized_ = true;
}

void SteadySensitivity::prepare(const FlowState& at, const TurbineCommands& commands) {
  WFLAB_DEMAND(at.x.size() == lin_.size());
  lin_.assemble_steady_linearization(at, commands);
  klu_->analyze(lin_.steady_jacobian(), {});
  analyzed_ = true;
  linearized_ = false;
  current_factorized_ = false;
  have_lambda_ = false;
  factor_age_ = refinement_.refactor_every;  // no factorization of a K to refine with: the next linearize() makes one
}

void SteadySensitivity::factorize_current() {
  if (!analyzed_) {
    klu_->analyze(lin_.steady_jacobian(), {});
    analyzed_ = true;
  }
  klu_->factorize(lin_.steady_jacobian());
  current_factorized_ = true;
  factor_age_ = 0;
}

bool SteadySensitivity::refine_adjoint() {
  const double target = refinement_.tol * rhs_.norm();
  for (int step = 0; step < refinement_.max_steps; ++step) {
    residual_ = rhs_;
    residual_.noalias() -= lin_.steady_jacobian().transpose() * lambda_;
    if (residual_.norm() <= target) return true;
    klu_->solve_transposed(residual_, correction_);
    lambda_ += correction_;
    ++solves_;
  }
  residual_ = rhs_;
  residual_.noalias() -= lin_.steady_jacobian().transpose() * lambda_;
  return residual_.norm() <= target;
}

const Eigen::MatrixXd& SteadySensitivity::forward() {
  WFLAB_DEMAND(linearized_);
  if (!current_factorized_) factorize_current();
  z_ = lin_.input_matrix();
  klu_->solve_in_place(z_);
  solves_ += static_cast<int>(z_.cols());
  s_.noalias() = output_state_jacobian() * z_;
  s_ += output_input_jacobian();
  forward_done_ = true;
  return s_;
}

void SteadySensitivity::linearize_thrust(const FlowState& at, const TurbineCommands& commands) {
  WFLAB_DEMAND(linearized_);
  lin_.assemble_thrust_jacobians(at, commands);
  thrust_linearized_ = true;
}

const Eigen::MatrixXd& SteadySensitivity::thrust_forward() {
  WFLAB_DEMAND(thrust_linearized_ && forward_done_);
  s_thrust_.noalias() = lin_.thrust_state_jacobian() * z_;
  s_thrust_ += lin_.thrust_input_jacobian();
  return s_thrust_;
}

const Eigen::VectorXd& SteadySensitivity::thrust_adjoint(const Eigen::VectorXd& w) {
  WFLAB_DEMAND(thrust_linearized_);
  WFLAB_DEMAND(w.size() == lin_.num_turbines());
  if (!current_factorized_) factorize_current();
  rhs_.noalias() = lin_.thrust_state_jacobian().transpose() * w;
  klu_->solve_transposed(rhs_, lambda_thrust_);
  solves_ += 1;
  stw_thrust_.noalias() = lin_.input_matrix().transpose() * lambda_thrust_;
  stw_thrust_.noalias() += lin_.thrust_input_jacobian().transpose() * w;
  return stw_thrust_;
}

const Eigen::VectorXd& SteadySensitivity::adjoint(const Eigen::VectorXd& w) {
  WFLAB_DEMAND(linearized_);
  WFLAB_DEMAND(w.size() == lin_.num_turbines());
  rhs_.noalias() = output_state_jacobian().transpose() * w;
  if (current_factorized_ || !have_lambda_ || !refine_adjoint()) {
    if (!current_factorized_) factorize_current();
    klu_->solve_transposed(rhs_, lambda_);
    solves_ += 1;
  }
  have_lambda_ = true;
  stw_.noalias() = lin_.input_matrix().transpose() * lambda_;
  stw_.noalias() += output_input_jacobian().transpose() * w;
  return stw_;
}

}  // namespace wflab::model
