#include "wflab/model/horizon.hpp"

#include <algorithm>
#include <limits>

#include "wflab/core/assert.hpp"

namespace wflab::model {

HorizonPredictor::HorizonPredictor(const ModelParams& params, const SolverOptions& options)
    : model_(params, options), lin_(model_) {
  ones_ = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(model_.num_turbines()));
}

double HorizonPredictor::simulate(const FlowState& x0, std::span<const TurbineCommands> q, bool store,
                                  const std::vector<Eigen::VectorXd>* guesses, bool shifted) {
  const std::size_t np = q.size();
  WFLAB_DEMAND(np >= 1);
  WFLAB_DEMAND(!guesses || guesses->size() + 1 >= np);
  if (store && traj_.size() < np) traj_.resize(np);
  solutions_.resize(np - 1);
  work_ = x0;
  if (work_.step == 0) work_.step = 1;  // no first-step relaxation inside a prediction
  double total = 0.0;
  min_rotor_u_ = std::numeric_limits<double>::infinity();
  const auto account = [&](const TurbineOutputs& out) {
    for (double u : out.rotor_u) min_rotor_u_ = std::min(min_rotor_u_, u);
    return out.total_power();
  };
  for (std::size_t j = 0; j < np; ++j) {
    if (store) traj_[j] = work_;
    if (j + 1 == np) {
      total += account(model_.outputs(work_, q[j]));
    } else {
      const Eigen::VectorXd* guess = nullptr;
      if (guesses && shifted) {
        guess_ = (*guesses)[j] + work_.x - (j == 0 ? x0.x : (*guesses)[j - 1]);
        guess = &guess_;
      } else if (guesses) {
        guess = &(*guesses)[j];
      }
      total += account(model_.step(work_, q[j], guess));
      solutions_[j] = work_.x;
      ++solves_;
      krylov_ += model_.last_solve_stats().iterations;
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
  const bool have_warm = psi_store_.size() == np;
  if (!have_warm) psi_store_.assign(np, Eigen::VectorXd::Zero(n));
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
    // Warm start: the later adjoint ψ_{j+1} of this sweep, moved by the difference ψ_j − ψ_{j+1}
    // of the previous call's sweep (shifted) when there is one. (The previous ψ_j alone is a poor
    // guess: the inputs change between calls and the horizon's end moves.)
    if (have_warm) {
      if (jj + 1 < np)
        psi_ = psi_next_ + psi_store_[jj] - psi_old_next_;
      else
        psi_ = psi_store_[jj];
      psi_old_next_ = psi_store_[jj];  // the previous call's ψ_j, before it is overwritten
    } else {
      psi_ = psi_next_;
    }
    model_.solve_transposed(traj_[jj - 1], rhs_, psi_);
    ++solves_;
    krylov_ += model_.last_solve_stats().iterations;
    psi_store_[jj] = psi_;
    psi_next_.swap(psi_);
  }
  (void)nt;
}

void HorizonPredictor::shift_adjoint_warm_start(std::size_t shift) {
  if (psi_store_.empty() || shift == 0) return;
  const std::size_t r = std::min(shift, psi_store_.size());
  std::rotate(psi_store_.begin(), psi_store_.begin() + static_cast<std::ptrdiff_t>(r), psi_store_.end());
  for (std::size_t j = psi_store_.size() - r; j < psi_store_.size(); ++j) psi_store_[j] = psi_store_[psi_store_.size() - r - 1];
}

}  // namespace wflab::model
