#pragma once
/// @file The analysis step of the stochastic (perturbed-observation) ensemble Kalman filter
/// [Evensen 2003], as WFObs uses it (estimation.md §3), on plain matrices: no model, no grid,
/// so it can be checked against the Kalman filter on a linear model.
#include <Eigen/Core>

namespace wflab::estimation {

/// X (n x N, one member a column) is updated in place:
///   A = X - x̄, B = Ŷ - ȳ, C_xy = A Bᵀ/(N-1), C_yy = B Bᵀ/(N-1),
///   K = (ρ_xy ∘ C_xy)(ρ_yy ∘ C_yy + diag(σ²))⁻¹,  X_j += K (y + ε_j - Ŷ_j).
/// @param predicted Ŷ (m x N): each member's predicted measurements
/// @param y the m measurements; @param sigma their noise standard deviations (> 0)
/// @param perturbations ε (m x N), drawn from N(0, diag(σ²)) by the caller
/// @param rho_xy ρ_xy (n x m) or nullptr (no localisation); @param rho_yy ρ_yy (m x m) or nullptr
/// m = 0 leaves X unchanged. @pre N >= 2.
void enkf_analysis(Eigen::Ref<Eigen::MatrixXd> X, const Eigen::MatrixXd& predicted, const Eigen::VectorXd& y,
                   const Eigen::VectorXd& sigma, const Eigen::MatrixXd& perturbations, const Eigen::MatrixXd* rho_xy,
                   const Eigen::MatrixXd* rho_yy);

/// Multiplicative inflation of the anomalies: X_j ← x̄ + r (X_j − x̄).
void inflate(Eigen::Ref<Eigen::MatrixXd> X, double r);
/// The same with a factor per row: X(i, j) ← x̄_i + f_i (X(i, j) − x̄_i).
void inflate_rows(Eigen::Ref<Eigen::MatrixXd> X, const Eigen::VectorXd& f);

}  // namespace wflab::estimation
