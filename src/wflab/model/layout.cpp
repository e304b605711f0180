#include "wflab/model/layout.hpp"

#include <cmath>
#include <limits>

namespace wflab::model {

namespace {
template <class Coord>
int nearest_line(int count, double target, Coord coord) {
  int best = 1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 1; i <= count; ++i) {
    const double d = std::abs(coord(i) - target);
    if (d < best_d) {  // strict: ties keep the smaller index, as MATLAB's min
      best_d = d;
      best = i;
    }
  }
  return best;
}
}  // namespace

RotorCells locate_rotor(const Grid& grid, const TurbinePosition& pos, double diameter) {
  RotorCells c;
  c.column = nearest_line(grid.nx(), pos.x, [&](int i) { return grid.x(i); });
  c.j_lo = nearest_line(grid.ny(), pos.y - diameter / 2, [&](int j) { return grid.y(j); });
  c.j_hi = nearest_line(grid.ny(), pos.y + diameter / 2, [&](int j) { return grid.y(j); });
  return c;
}

std::vector<RotorCells> locate_rotors(const Grid& grid, const ModelParams& params) {
  std::vector<RotorCells> out;
  out.reserve(params.turbines.size());
  for (std::size_t t = 0; t < params.turbines.size(); ++t)
    out.push_back(locate_rotor(grid, params.turbines[t], params.diameter_of(t)));
  return out;
}

}  // namespace wflab::model
