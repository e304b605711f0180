#include "wflab/model/horizon.hpp"

#include <algorithm>

#include "wflab/core/assert.hpp"

namespace wflab::model {

HorizonPredictor::HorizonPredictor(const ModelParams& params, const SolverOptions& options)
    : model_(params, options), lin_(model_) {
  ones_ = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(model_.num_turbines()));
}

double HorizonPredictor::simulate(const FlowState& x0, std::span<const TurbineCommands> q, bool store) {
  const std::size_t np = q.size();
  WFLAB_DEMAND(np >= 1);
  if (store && traj_.size() < np) traj_.resize(np);
  work_ = x0;
  if (work_.step == 0) work_.step = 1;  // no first-step relaxation inside a prediction
  double total = 0.0;
  for (std::size_t j = 0; j < np; ++j) {
    if (store) traj_[j] = work_;
    if (j + 1 == np) {
      total += model_.outputs(work_, q[j]).total_power();
    } else {
      total += model_.step(work_, q[j]).total_power();
      ++solves_;
    }
  }
  stored_ = store ? np : 0;
  return total;
}

void HorizonPredictor::gradient(std::span<const TurbineCommands> q, const AdjointOptions& o,
                                std::vector<Eigen::VectorXd>& grad) {
  const std::size_t np = q.size();
  WFLAB_DEMAND(stored_ == np);
  const auto n = static_cast<Eigen::Index>(model_.grid().n());
  const auto nt = static_cast<Eigen::Index>(model_.num_turbines());
  grad.resize(np);
  psi_next_.setZero(n);  // ψ_{j+1}, starting with ψ_{Np} = 0
  if (psi_.size() != n) psi_.setZero(n);
  for (std::size_t jj = np; jj-- > 0;) {
    const FlowState& xj = traj_[jj];
    // ∂𝒥/∂q_j = D_jᵀ 1 + B_jᵀ ψ_{j+1}.
    lin_.assemble_power_jacobians(xj, q[jj]);
    Eigen::VectorXd g = lin_.power_input_jacobian().transpose() * ones_;
    if (jj + 1 < np) g.noalias() += lin_.assemble_input_matrix(xj, q[jj]).transpose() * psi_next_;
    grad[jj] = std::move(g);
    if (jj == 0) break;
    // E(X_{j-1})ᵀ ψ_j = C_jᵀ 1 + 𝒜_jᵀ ψ_{j+1}  (author: C_{j-1}ᵀ 1).
    if (o.author_indexing) lin_.assemble_power_jacobians(traj_[jj - 1], q[jj - 1]);
    rhs_.noalias() = lin_.power_state_jacobian().transpose() * ones_;
    if (jj + 1 < np) {
      const FlowState& y = o.convective_jacobian_at_next_state ? traj_[jj + 1] : xj;
      rhs_.noalias() += lin_.assemble_state_matrix(xj, q[jj], y.x).transpose() * psi_next_;
    }
    psi_ = psi_next_;  // warm start from the later adjoint (the adjoint varies slowly along j)
    model_.solve_transposed(traj_[jj - 1], rhs_, psi_);
    ++solves_;
    psi_next_.swap(psi_);
  }
  (void)nt;
}

}  // namespace wflab::model
