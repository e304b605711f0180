#pragma once
/// @file Staggered grid and the ordering of the unknowns (spec/wfsim-model.md §1).
///
/// Field arrays are Nx*Ny, addressed with 1-based (i, J) as in the spec: index (i-1)*Ny + (J-1).
/// Unknowns: u at i = 3..Nx-1, J = 2..Ny-1; v at I = 2..Nx-1, j = 3..Ny-1; p at I = 2..Nx-1,
/// J = 2..Ny-1 without (Nx-1, 2) and (Nx-1, Ny-1). X = (u-block, v-block, p-block), y fastest.
#include <vector>

namespace wflab::model {

class Grid {
 public:
  /// @pre nx >= 6, ny >= 6, lengths > 0 (validated by io/config).
  Grid(double length_x, double length_y, int nx, int ny);

  [[nodiscard]] int nx() const noexcept { return nx_; }
  [[nodiscard]] int ny() const noexcept { return ny_; }
  [[nodiscard]] double dx() const noexcept { return dx_; }
  [[nodiscard]] double dy() const noexcept { return dy_; }
  [[nodiscard]] double length_x() const noexcept { return lx_; }
  [[nodiscard]] double length_y() const noexcept { return ly_; }

  /// Primary coordinates X_i = (i-1) Lx/(Nx-1), Y_J likewise (1-based; spec §1.1). Computed as
  /// (i-1)*L/(N-1) so exact ties break as in MATLAB (spec §7.4).
  [[nodiscard]] double x(int i) const { return (i - 1) * lx_ / (nx_ - 1); }
  [[nodiscard]] double y(int j) const { return (j - 1) * ly_ / (ny_ - 1); }
  /// Secondary (midpoint) coordinates X'_i = (i-1/2) dx, Y'_j = (j-1/2) dy.
  [[nodiscard]] double x_mid(int i) const { return (i - 0.5) * dx_; }
  [[nodiscard]] double y_mid(int j) const { return (j - 0.5) * dy_; }

  /// Index into an Nx*Ny field array, 1-based (i, J).
  [[nodiscard]] int field(int i, int j) const { return (i - 1) * ny_ + (j - 1); }
  [[nodiscard]] int field_size() const { return nx_ * ny_; }

  [[nodiscard]] int nu() const noexcept { return nu_; }
  [[nodiscard]] int nv() const noexcept { return nv_; }
  [[nodiscard]] int np() const noexcept { return np_; }
  [[nodiscard]] int n() const noexcept { return nu_ + nv_ + np_; }

  /// Position of u[i][J] in X (0-based), or -1 if not an unknown.
  [[nodiscard]] int u_unknown(int i, int j) const;
  /// Position of v[I][j] in X, or -1.
  [[nodiscard]] int v_unknown(int i, int j) const;
  /// Position of p[I][J] in X, or -1 (includes the two removed cells).
  [[nodiscard]] int p_unknown(int i, int j) const;

 private:
  double lx_, ly_;
  int nx_, ny_;
  double dx_, dy_;
  int nu_, nv_, np_;
  std::vector<int> p_index_;  // field index -> position in X (or -1)
};

}  // namespace wflab::model
