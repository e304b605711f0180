#include "wflab/estimation/analysis.hpp"

#include <Eigen/Cholesky>

#include "wflab/core/assert.hpp"

namespace wflab::estimation {

void enkf_analysis(Eigen::Ref<Eigen::MatrixXd> X, const Eigen::MatrixXd& predicted, const Eigen::VectorXd& y,
                   const Eigen::VectorXd& sigma, const Eigen::MatrixXd& perturbations, const Eigen::MatrixXd* rho_xy,
                   const Eigen::MatrixXd* rho_yy) {
  const Eigen::Index n = X.rows(), N = X.cols(), m = predicted.rows();
  WFLAB_DEMAND(N >= 2 && predicted.cols() == N && y.size() == m && sigma.size() == m && perturbations.rows() == m &&
               perturbations.cols() == N);
  if (m == 0) return;
  WFLAB_DEMAND(!rho_xy || (rho_xy->rows() == n && rho_xy->cols() == m));
  WFLAB_DEMAND(!rho_yy || (rho_yy->rows() == m && rho_yy->cols() == m));
  const Eigen::VectorXd xbar = X.rowwise().mean();
  const Eigen::VectorXd ybar = predicted.rowwise().mean();
  const Eigen::MatrixXd A = X.colwise() - xbar;
  const Eigen::MatrixXd B = predicted.colwise() - ybar;
  const double scale = 1.0 / static_cast<double>(N - 1);
  Eigen::MatrixXd Cxy = scale * (A * B.transpose());
  Eigen::MatrixXd Cyy = scale * (B * B.transpose());
  if (rho_xy) Cxy = Cxy.cwiseProduct(*rho_xy);
  if (rho_yy) Cyy = Cyy.cwiseProduct(*rho_yy);
  Cyy.diagonal() += sigma.cwiseAbs2();
  // Innovations of the perturbed observations, then K D = Cxy (Cyy + R)⁻¹ D.
  Eigen::MatrixXd D = (perturbations - predicted).colwise() + y;
  const Eigen::LDLT<Eigen::MatrixXd> S(Cyy);
  X.noalias() += Cxy * S.solve(D);
}

void inflate(Eigen::Ref<Eigen::MatrixXd> X, double r) {
  if (r == 1.0) return;
  const Eigen::VectorXd xbar = X.rowwise().mean();
  X = ((X.colwise() - xbar) * r).colwise() + xbar;
}

void inflate_rows(Eigen::Ref<Eigen::MatrixXd> X, const Eigen::VectorXd& f) {
  WFLAB_DEMAND(f.size() == X.rows());
  const Eigen::VectorXd xbar = X.rowwise().mean();
  X = ((X.colwise() - xbar).array().colwise() * f.array()).matrix().colwise() + xbar;
}

}  // namespace wflab::estimation
