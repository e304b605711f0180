#include "wflab/model/horizon.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <thread>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"

namespace wflab::model {

HorizonPredictor::HorizonPredictor(const ModelParams& params, const solver::SolverOptions& options)
    : model_(params, options), lin_(model_), params_start_uniform_(params.start_uniform), first_step_iterations_(options.max_it) {
  ones_ = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(model_.num_turbines()));
}

void HorizonPredictor::set_first_step_relaxation(bool on) {
  if (on && !(params_start_uniform_ && first_step_iterations_ == 1))
    throw ConfigError("prediction_first_step_relaxed", "true",
                      "false for this case: the relaxed first step is WFSim's k = 1 step of a uniform start with one "
                      "iteration (time.start_uniform: true, solver.max_it: 1)");
  relax_first_ = on ? kWfsimFirstStepRelaxation : 1.0;
}

void HorizonPredictor::set_terminal_reward(double weight, const Eigen::VectorXd& slope, const TurbineCommands& q_ref) {
  WFLAB_DEMAND(slope.size() == 2 * static_cast<Eigen::Index>(model_.num_turbines()));
  WFLAB_DEMAND(q_ref.ct_prime.size() == model_.num_turbines() && q_ref.yaw.size() == model_.num_turbines());
  terminal_weight_ = weight;
  terminal_slope_ = slope;
  terminal_ref_ = q_ref;
}

const FlowState& HorizonPredictor::terminal_state() const {
  WFLAB_DEMAND(stored_ >= 1);
  return traj_[stored_ - 1];
}

double HorizonPredictor::simulate(const FlowState& x0, std::span<const TurbineCommands> q, bool store,
                                  const std::vector<Eigen::VectorXd>* guesses, bool shifted, bool stop_at_reversal) {
  const std::size_t np = q.size();
  WFLAB_DEMAND(np >= 1);
  WFLAB_DEMAND(!guesses || guesses->size() + 1 >= np);
  if (store && traj_.size() < np) traj_.resize(np);
  solutions_.resize(np - 1);
  work_ = x0;
  // The model relaxes the first step of a state that has never been stepped (step 0, spec §5.2):
  // with relaxation asked for, the first step is taken as if the state were fresh (a new WFSim
  // run), otherwise never. The step counter goes on from x0's either way.
  const long step0 = x0.step;
  work_.step = relax_first_ != 1.0 ? 0 : std::max(1L, x0.step);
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
      if (guesses && shifted && extrapolate_offset_ && j >= 2) {
        // The offset d_j = X_j − G_j extrapolated one step: G_{j+1} + 2 d_j − d_{j−1}.
        guess_ = (*guesses)[j] + 2.0 * (work_.x - (*guesses)[j - 1]) - (solutions_[j - 2] - (*guesses)[j - 2]);
        guess = &guess_;
      } else if (guesses && shifted) {
        guess_ = (*guesses)[j] + work_.x - (j == 0 ? x0.x : (*guesses)[j - 1]);
        guess = &guess_;
      } else if (guesses) {
        guess = &(*guesses)[j];
      }
      total += account(model_.step(work_, q[j], guess));
      if (j == 0 && relax_first_ != 1.0) work_.step = step0 + 1;  // the model counted from 0
      solutions_[j] = work_.x;
      ++solves_;
      krylov_ += model_.last_solve_stats().iterations;
      if (stop_at_reversal && min_rotor_u_ <= 0) {
        stored_ = 0;
        return total;  // partial: the caller rejects the plan anyway
      }
    }
  }
  stored_ = store ? np : 0;
  relax_first_stored_ = relax_first_;
  if (terminal_weight_ != 0) {
    const TurbineCommands& ql = q[np - 1];
    const std::size_t n = model_.num_turbines();
    double t = 0;
    for (std::size_t i = 0; i < n; ++i)
      t += terminal_slope_[static_cast<Eigen::Index>(i)] * (ql.ct_prime[i] - terminal_ref_.ct_prime[i]) +
           terminal_slope_[static_cast<Eigen::Index>(n + i)] * (ql.yaw[i] - terminal_ref_.yaw[i]);
    total += terminal_weight_ * t;
  }
  return total;
}

void HorizonPredictor::adjoint_terms(std::span<const FlowState> traj, std::span<const TurbineCommands> q,
                                     const AdjointOptions& o, std::size_t jj, AdjointTerms& out) {
  const std::size_t np = q.size();
  const FlowState& xj = traj[jj];
  lin_.assemble_power_jacobians(xj, q[jj]);
  out.d1.noalias() = lin_.power_input_jacobian().transpose() * ones_;  // D_jᵀ 1
  if (jj + 1 < np) {
    const auto& b = lin_.assemble_input_matrix(xj, q[jj]);
    out.b_values.assign(b.valuePtr(), b.valuePtr() + b.nonZeros());
  }
  if (jj == 0) return;
  if (o.author_indexing) lin_.assemble_power_jacobians(traj[jj - 1], q[jj - 1]);  // C_{j-1}
  out.c1.noalias() = lin_.power_state_jacobian().transpose() * ones_;             // C_jᵀ 1
  if (jj + 1 < np) {
    const FlowState& y = o.convective_jacobian_at_next_state ? traj[jj + 1] : xj;
    const auto& a = lin_.assemble_state_matrix(xj, q[jj], y.x);
    out.a_values.assign(a.valuePtr(), a.valuePtr() + a.nonZeros());
  }
}

void HorizonPredictor::gradient(std::span<const TurbineCommands> q, const AdjointOptions& o,
                                std::vector<Eigen::VectorXd>& grad, HorizonPredictor* helper) {
  const std::size_t np = q.size();
  WFLAB_DEMAND(stored_ == np);
  WFLAB_DEMAND(helper != this);
  const auto n = static_cast<Eigen::Index>(model_.grid().n());
  grad.resize(np);
  psi_next_.setZero(n);  // ψ_{j+1}, starting with ψ_{Np} = 0
  if (psi_.size() != n) psi_.setZero(n);
  const bool have_warm = psi_store_.size() == np;
  if (!have_warm) psi_store_.assign(np, Eigen::VectorXd::Zero(n));
  const std::span<const FlowState> traj(traj_.data(), np);

  // The terms of step j that do not depend on ψ (B_j, 𝒜_j, C_jᵀ1, D_jᵀ1; 𝒜_j's assembly is most of
  // the adjoint's work outside the solves) come from a ring of slots, filled by the helper's
  // Linearization on a second thread a few steps ahead, or here. Same arithmetic either way.
  constexpr std::size_t kSlots = 8;
  if (slots_.size() != kSlots) slots_.resize(kSlots);
  std::atomic<std::size_t> produced{np};  // the helper has filled the slots of steps >= produced
  std::atomic<std::size_t> consumed{np};  // this thread is done with the slots of steps >= consumed
  std::atomic<bool> stop{false};
  std::atomic<bool> helper_failed{false};
  std::exception_ptr helper_error;  // written before helper_failed is set
  std::thread producer;
  if (helper) {
    producer = std::thread([&] {
      try {
        for (std::size_t jj = np; jj-- > 0;) {
          while (consumed.load(std::memory_order_acquire) > jj + kSlots)  // slot still in use
            if (stop.load(std::memory_order_relaxed)) return; else std::this_thread::yield();
          helper->adjoint_terms(traj, q, o, jj, slots_[jj % kSlots]);
          produced.store(jj, std::memory_order_release);
        }
      } catch (...) {
        helper_error = std::current_exception();
        helper_failed.store(true, std::memory_order_release);
        produced.store(0, std::memory_order_release);
      }
    });
  }
  struct JoinOnExit {
    std::thread& t;
    std::atomic<bool>& stop;
    ~JoinOnExit() {
      stop.store(true);
      if (t.joinable()) t.join();
    }
  } join_on_exit{producer, stop};
  // Patterns of B and 𝒜 (fixed at construction, identical in every instance); values from the slot.
  const Linearization& pattern = helper ? helper->lin_ : lin_;
  const auto& bp = pattern.input_matrix();
  const auto& ap = pattern.state_matrix();

  for (std::size_t jj = np; jj-- > 0;) {
    AdjointTerms& t = slots_[jj % kSlots];
    if (helper) {
      while (produced.load(std::memory_order_acquire) > jj) std::this_thread::yield();
      if (helper_failed.load(std::memory_order_acquire)) std::rethrow_exception(helper_error);
    } else {
      adjoint_terms(traj, q, o, jj, t);
    }
    // ∂𝒥/∂q_j = D_jᵀ 1 + B_jᵀ ψ_{j+1}.
    Eigen::VectorXd g = t.d1;
    if (jj + 1 < np) {
      const Eigen::Map<const solver::SparseMatrix> b(bp.rows(), bp.cols(), bp.nonZeros(), bp.outerIndexPtr(),
                                                     bp.innerIndexPtr(), t.b_values.data());
      if (jj == 0 && relax_first_stored_ != 1.0)
        g.noalias() += relax_first_stored_ * (b.transpose() * psi_next_);  // ∂X_1/∂q_0 = α E⁻¹ B_0
      else
        g.noalias() += b.transpose() * psi_next_;
    }
    if (jj + 1 == np && terminal_weight_ != 0) g.noalias() += terminal_weight_ * terminal_slope_;  // ∂T/∂q_{Np−1}
    grad[jj] = std::move(g);
    if (jj == 0) break;
    // E(X_{j-1})ᵀ ψ_j = C_jᵀ 1 + 𝒜_jᵀ ψ_{j+1}  (author: C_{j-1}ᵀ 1).
    rhs_ = t.c1;
    if (jj + 1 < np) {
      const Eigen::Map<const solver::SparseMatrix> a(ap.rows(), ap.cols(), ap.nonZeros(), ap.outerIndexPtr(),
                                                     ap.innerIndexPtr(), t.a_values.data());
      rhs_.noalias() += a.transpose() * psi_next_;
    }
    consumed.store(jj, std::memory_order_release);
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
}

void HorizonPredictor::shift_adjoint_warm_start(std::size_t shift) {
  if (psi_store_.empty() || shift == 0) return;
  const std::size_t r = std::min(shift, psi_store_.size());
  std::rotate(psi_store_.begin(), psi_store_.begin() + static_cast<std::ptrdiff_t>(r), psi_store_.end());
  for (std::size_t j = psi_store_.size() - r; j < psi_store_.size(); ++j) psi_store_[j] = psi_store_[psi_store_.size() - r - 1];
}

}  // namespace wflab::model
