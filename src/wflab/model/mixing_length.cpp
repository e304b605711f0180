#include "wflab/model/mixing_length.hpp"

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
    for (int i = 1; i <= nx; ++i) {
      for (int j = 1; j <= ny; ++j) {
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
