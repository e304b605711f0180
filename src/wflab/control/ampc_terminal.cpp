#include "wflab/control/ampc_terminal.hpp"

#include <string>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"
#include "wflab/model/sensitivity.hpp"
#include "wflab/model/steady_state.hpp"
#include "wflab/model/wind_farm_model.hpp"
#include "wflab/solver/linear_solver.hpp"

namespace wflab::control {

SteadyTerminalCost::SteadyTerminalCost(const model::ModelParams& params, const solver::SolverOptions& options,
                                       TerminalCost kind, double weight_steps, double p_ref_w, double mu,
                                       double mu_yaw_rad2)
    : kind_(kind), p_ref_w_(p_ref_w), mu_(mu), mu_yaw_rad2_(mu_yaw_rad2) {
  WFLAB_DEMAND(kind != TerminalCost::first_order);
  scale_ = kind == TerminalCost::steady_power ? weight_steps : weight_steps * p_ref_w;
  model_ = std::make_unique<model::WindFarmModel>(params, options);
  solver_ = std::make_unique<model::SteadySolver>(*model_);
  trial_solver_ = std::make_unique<model::SteadySolver>(*model_);
  sensitivity_ = std::make_unique<model::SteadySensitivity>(*model_);
}

SteadyTerminalCost::~SteadyTerminalCost() = default;

SteadyTerminalCost::Value SteadyTerminalCost::evaluate(const model::FlowState& from, const model::TurbineCommands& q,
                                                       bool with_gradient) {
  model::SteadyOptions o;
  o.max_time_steps = with_gradient ? kMaxTimeSteps : 0;  // trials: Newton from `from` alone
  Value v;
  v.steady = from;
  const model::SteadyReport rep = (with_gradient ? *solver_ : *trial_solver_).solve(*model_, v.steady, q, o);
  if (!rep.converged)
    throw NumericalError(v.steady.step, v.steady.time_s, "steady terminal cost (Newton on F_ss)",
                         "not converged after " + std::to_string(rep.time_steps) + " time steps and " +
                             std::to_string(rep.newton_iterations) + " Newton iterations (relative residual " +
                             std::to_string(rep.residual) + ")");
  v.newton_iterations = rep.newton_iterations;
  v.time_steps = rep.time_steps;
  v.farm_power_w = model_->outputs(v.steady, q).total_power();
  // f = −P_ss (steady_power) or J (sfo_cost), T = −scale f (file comment).
  double f = -v.farm_power_w;
  if (kind_ == TerminalCost::sfo_cost) {
    const double e = (v.farm_power_w - p_ref_w_) / p_ref_w_;
    f = e * e;
    for (double c : q.ct_prime) f += mu_ * c * c;
    for (double g : q.yaw) f += mu_yaw_rad2_ * g * g;
  }
  v.value = -scale_ * f;
  if (!with_gradient) return v;
  const std::size_t n = q.ct_prime.size();
  Eigen::VectorXd grad;
  try {
    sensitivity_->linearize(v.steady, q);
    const Eigen::VectorXd& dp = sensitivity_->adjoint(Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n)));  // Sᵀ1
    if (kind_ == TerminalCost::steady_power) {
      grad = -dp;
    } else {
      grad = (2.0 * (v.farm_power_w - p_ref_w_) / (p_ref_w_ * p_ref_w_)) * dp;
      for (std::size_t t = 0; t < n; ++t) {
        grad[static_cast<Eigen::Index>(t)] += 2.0 * mu_ * q.ct_prime[t];
        grad[static_cast<Eigen::Index>(n + t)] += 2.0 * mu_yaw_rad2_ * q.yaw[t];
      }
    }
  } catch (const solver::LinearSolverFailure& e) {
    throw NumericalError(v.steady.step, v.steady.time_s, "steady terminal cost (KLU factorization of K = dF_ss/dX)",
                         e.what());
  }
  v.gradient = -scale_ * grad;
  return v;
}

}  // namespace wflab::control
