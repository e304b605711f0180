#include "wflab/model/mixing_length.hpp"

#include <algorithm>
#include <cmath>

namespace wflab::model {

std::vector<double> mixing_length_field(const Grid& grid, const ModelParams& params) {
  // WFSim writes tan, not atan (spec §3 item 1); identical for the benchmark (v_inf = 0).
  return mixing_length_field(grid, params, mixing_length_angle(params.u_inf, params.v_inf));
}

std::vector<double> mixing_length_field(const Grid& grid, const ModelParams& params, double theta) {
  const int nx = grid.nx();
  const int ny = grid.ny();
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  std::vector<double> raw(static_cast<std::size_t>(nx * ny), 0.0);
  for (std::size_t k = 0; k < params.turbines.size(); ++k) {
    const TurbinePosition& t = params.turbines[k];
    const double half_d = params.diameter_of(k) / 2;
    // Only the points in the bounding box of the rotated ramp rectangle (its four corners), with
    // two cells to spare, can pass the test below: the others are skipped (a ramp covers a few
    // percent of the domain; an estimator's members rebuild this field for their own direction
    // every step). The points inside get the same test and sums as before, so l is unchanged.
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (const double xr : {params.d_lower, params.d_upper})
      for (const double yr : {-half_d, half_d}) {
        const double px = xr * c - yr * s, py = xr * s + yr * c;
        lo_x = std::min(lo_x, px), hi_x = std::max(hi_x, px), lo_y = std::min(lo_y, py), hi_y = std::max(hi_y, py);
      }
    const int i_lo = std::max(1, static_cast<int>(std::floor((t.x + lo_x) / grid.dx() + 0.5)) - 2);
    const int i_hi = std::min(nx, static_cast<int>(std::ceil((t.x + hi_x) / grid.dx() + 0.5)) + 2);
    const int j_lo = std::max(1, static_cast<int>(std::floor((t.y + lo_y) / grid.dy() + 1.0)) - 2);
    const int j_hi = std::min(ny, static_cast<int>(std::ceil((t.y + hi_y) / grid.dy() + 1.0)) + 2);
    for (int i = i_lo; i <= i_hi; ++i) {
      for (int j = j_lo; j <= j_hi; ++j) {
        const double dx = grid.x_mid(i) - t.x;
        const double dy = grid.y(j) - t.y;
        const double xr = dx * c + dy * s;
        const double yr = -dx * s + dy * c;
        if (xr > params.d_lower && xr < params.d_upper && yr > -half_d && yr <= half_d) {
          raw[grid.field(i, j)] += (xr - params.d_lower) * params.lm_slope;
        }
      }
    }
  }

  // 3x3 disk kernel of radius 1 (sum 1).
  constexpr double k0 = 0.3183098861837907;
  constexpr double ke = 0.1453439474302194;
  constexpr double kc = 0.02507858102383297;
  const double kernel[3][3] = {{kc, ke, kc}, {ke, k0, ke}, {kc, ke, kc}};
  std::vector<double> out(raw.size(), 0.0);
  for (int i = 1; i <= nx; ++i) {
    for (int j = 1; j <= ny; ++j) {
      double acc = 0.0;
      for (int a = -1; a <= 1; ++a) {
        for (int b = -1; b <= 1; ++b) {
          const int ii = i + a;
          const int jj = j + b;
          if (ii < 1 || ii > nx || jj < 1 || jj > ny) continue;
          acc += kernel[a + 1][b + 1] * raw[grid.field(ii, jj)];
        }
      }
      out[grid.field(i, j)] = acc;
    }
  }
  return out;
}

}  // namespace wflab::model
