// The EnKF's pieces against facts that do not come from the code under test (estimation.md §6):
// the Gaspari-Cohn function's own properties, the Kalman filter on a linear scalar model, and the
// analysis written out entry by entry.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/LU>

#include "wflab/estimation/analysis.hpp"
#include "wflab/estimation/localization.hpp"
#include "wflab/estimation/random.hpp"

using namespace wflab::estimation;

TEST(GaspariCohn, IsOneAtZeroZeroFromTwiceTheLengthAndSmoothAtItsJoints) {
  const double c = 131.0;
  EXPECT_EQ(gaspari_cohn(0.0, c), 1.0);
  EXPECT_NEAR(gaspari_cohn(2.0 * c, c), 0.0, 1e-15);
  EXPECT_EQ(gaspari_cohn(2.0 * c + 1e-9, c), 0.0);
  EXPECT_EQ(gaspari_cohn(5.0 * c, c), 0.0);
  // Continuous with a continuous first derivative at z = 1 and z = 2 (one-sided differences).
  for (double z : {1.0, 2.0}) {
    const double h = 1e-6 * c, d = z * c;
    EXPECT_NEAR(gaspari_cohn(d - h, c), gaspari_cohn(d + h, c), 4 * h / c) << z;  // |ρ'| < 2/c
    const double left = (gaspari_cohn(d, c) - gaspari_cohn(d - h, c)) / h;
    const double right = (gaspari_cohn(d + h, c) - gaspari_cohn(d, c)) / h;
    EXPECT_NEAR(left, right, 1e-4 / c) << z;  // O(h ρ''), |ρ''| < 10/c^2
  }
  // A correlation that falls with distance, symmetric in the sign of d; off for c <= 0.
  for (double d = 0; d < 2 * c; d += c / 10) EXPECT_GE(gaspari_cohn(d, c), gaspari_cohn(d + c / 10, c));
  EXPECT_EQ(gaspari_cohn(-50.0, c), gaspari_cohn(50.0, c));
  EXPECT_EQ(gaspari_cohn(1e6, 0.0), 1.0);
  // GC1999 eq. (4.10) at z = 1/2 by hand: -1/4/32 + 1/2/16 + 5/8/8 - 5/3/4 + 1.
  EXPECT_NEAR(gaspari_cohn(0.5 * c, c), -0.25 / 32 + 0.5 / 16 + 0.625 / 8 - (5.0 / 3.0) / 4 + 1.0, 1e-15);
}

TEST(NormalStream, IsAFunctionOfItsKeyAndHasUnitVariance) {
  NormalStream a(7, 3, 11, Purpose::process_noise), b(7, 3, 11, Purpose::process_noise);
  NormalStream other_member(7, 4, 11, Purpose::process_noise), other_purpose(7, 3, 11, Purpose::observation);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.next();
    EXPECT_EQ(x, b.next());
    s += x, s2 += x * x;
  }
  EXPECT_NE(NormalStream(7, 3, 11, Purpose::process_noise).next(), other_member.next());
  EXPECT_NE(NormalStream(7, 3, 11, Purpose::process_noise).next(), other_purpose.next());
  EXPECT_NEAR(s / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
}

namespace {
// The analysis mean and variance of a scalar state x ~ N(mu, P) measured as y = x + v, v ~ N(0, R),
// by the stochastic EnKF with N members.
std::pair<double, double> scalar_enkf(int N, double mu, double P, double R, double y, std::uint64_t seed) {
  Eigen::MatrixXd X(1, N), Y(1, N), E(1, N);
  for (int j = 0; j < N; ++j) {
    NormalStream s(seed, static_cast<std::uint64_t>(j), 0, Purpose::initial_state);
    X(0, j) = mu + std::sqrt(P) * s.next();
    Y(0, j) = X(0, j);  // h(x) = x
    E(0, j) = std::sqrt(R) * s.next();
  }
  enkf_analysis(X, Y, Eigen::VectorXd::Constant(1, y), Eigen::VectorXd::Constant(1, std::sqrt(R)), E, nullptr, nullptr);
  const double m = X.mean();
  return {m, (X.array() - m).square().sum() / (N - 1)};
}
}  // namespace

TEST(EnkfAnalysis, ConvergesToTheKalmanFilterOnALinearScalarModelAsOneOverRootN) {
  const double mu = 1.0, P = 4.0, R = 1.0, y = 3.0;
  const double K = P / (P + R), mean_kf = mu + K * (y - mu), var_kf = (1 - K) * P;  // the Kalman filter
  double err_small = 0, err_large = 0;
  const int seeds = 8;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const auto [m1, v1] = scalar_enkf(100, mu, P, R, y, seed);
    const auto [m2, v2] = scalar_enkf(10000, mu, P, R, y, seed);
    err_small += std::abs(m1 - mean_kf) + std::abs(v1 - var_kf);
    err_large += std::abs(m2 - mean_kf) + std::abs(v2 - var_kf);
    EXPECT_NEAR(m2, mean_kf, 5 * std::sqrt(var_kf / 10000));
    EXPECT_NEAR(v2, var_kf, 6 * var_kf * std::sqrt(2.0 / 10000));
  }
  // 100x the members: the error falls by about 10x (1/sqrt(N)); at least 4x on 8 seeds.
  EXPECT_LT(err_large, err_small / 4) << err_small / seeds << " " << err_large / seeds;
}

TEST(EnkfAnalysis, EqualsTheGainWrittenOutEntryByEntryWithLocalisation) {
  const int n = 5, m = 3, N = 7;
  Eigen::MatrixXd X(n, N), Y(m, N), E(m, N), rxy(n, m), ryy(m, m);
  NormalStream s(42, 0, 0, Purpose::initial_state);
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < n; ++i) X(i, j) = 3.0 + s.next();
    for (int r = 0; r < m; ++r) Y(r, j) = X(r, j) * X(r + 1, j) + 0.1 * s.next();  // nonlinear h
    for (int r = 0; r < m; ++r) E(r, j) = 0.3 * s.next();
  }
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < m; ++r) rxy(i, r) = gaspari_cohn(100.0 * std::abs(i - r), 150.0);
  for (int r = 0; r < m; ++r)
    for (int q = 0; q < m; ++q) ryy(r, q) = gaspari_cohn(100.0 * std::abs(r - q), 150.0);
  const Eigen::VectorXd y = Eigen::Vector3d(9.5, 8.0, 10.5), sigma = Eigen::Vector3d(0.3, 0.4, 0.5);
  // By hand: means, covariances as sums over members, the Schur products, then K d_j.
  std::vector<double> xm(n, 0.0), ym(m, 0.0);
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < n; ++i) xm[i] += X(i, j) / N;
    for (int r = 0; r < m; ++r) ym[r] += Y(r, j) / N;
  }
  Eigen::MatrixXd Cxy = Eigen::MatrixXd::Zero(n, m), Cyy = Eigen::MatrixXd::Zero(m, m);
  for (int j = 0; j < N; ++j)
    for (int r = 0; r < m; ++r) {
      for (int i = 0; i < n; ++i) Cxy(i, r) += (X(i, j) - xm[i]) * (Y(r, j) - ym[r]) / (N - 1);
      for (int q = 0; q < m; ++q) Cyy(r, q) += (Y(r, j) - ym[r]) * (Y(q, j) - ym[q]) / (N - 1);
    }
  for (int r = 0; r < m; ++r)
    for (int q = 0; q < m; ++q) Cyy(r, q) = ryy(r, q) * Cyy(r, q) + (r == q ? sigma[r] * sigma[r] : 0.0);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < m; ++r) Cxy(i, r) *= rxy(i, r);
  const Eigen::MatrixXd K = Cxy * Cyy.inverse();
  Eigen::MatrixXd expected = X;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < n; ++i)
      for (int r = 0; r < m; ++r) expected(i, j) += K(i, r) * (y[r] + E(r, j) - Y(r, j));
  Eigen::MatrixXd got = X;
  enkf_analysis(got, Y, y, sigma, E, &rxy, &ryy);
  EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((got - X).cwiseAbs().maxCoeff(), 1e-2);  // the analysis did something
  // No measurements: nothing changes.
  Eigen::MatrixXd same = X;
  enkf_analysis(same, Eigen::MatrixXd(0, N), Eigen::VectorXd(0), Eigen::VectorXd(0), Eigen::MatrixXd(0, N), nullptr, nullptr);
  EXPECT_EQ(same, X);
}

TEST(EnkfAnalysis, InflationScalesTheAnomaliesAboutTheMean) {
  Eigen::MatrixXd X(2, 3);
  X << 1, 2, 3, 10, 10, 16;
  inflate(X, 2.0);
  Eigen::MatrixXd expected(2, 3);
  expected << 0, 2, 4, 8, 8, 20;
  EXPECT_LT((X - expected).cwiseAbs().maxCoeff(), 1e-14);
}
