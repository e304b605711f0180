#include "wflab/model/grid.hpp"

namespace wflab::model {

Grid::Grid(double length_x, double length_y, int nx, int ny)
    : lx_(length_x),
      ly_(length_y),
      nx_(nx),
      ny_(ny),
      dx_(length_x / (nx - 1)),
      dy_(length_y / (ny - 1)),
      nu_((nx - 3) * (ny - 2)),
      nv_((nx - 2) * (ny - 3)),
      np_((nx - 2) * (ny - 2) - 2),
      p_index_(static_cast<std::size_t>(nx * ny), -1) {
  // Lexicographic, y fastest; the two empty continuity cells of the last column are removed
  // and the rest keep their relative order (spec §1.3).
  int pos = nu_ + nv_;
  for (int i = 2; i <= nx - 1; ++i) {
    for (int j = 2; j <= ny - 1; ++j) {
      if (i == nx - 1 && (j == 2 || j == ny - 1)) continue;
      p_index_[field(i, j)] = pos++;
    }
  }
}

int Grid::u_unknown(int i, int j) const {
  if (i < 3 || i > nx_ - 1 || j < 2 || j > ny_ - 1) return -1;
  return (i - 3) * (ny_ - 2) + (j - 2);
}

int Grid::v_unknown(int i, int j) const {
  if (i < 2 || i > nx_ - 1 || j < 3 || j > ny_ - 1) return -1;
  return nu_ + (i - 2) * (ny_ - 3) + (j - 3);
}

int Grid::p_unknown(int i, int j) const {
  if (i < 1 || i > nx_ || j < 1 || j > ny_) return -1;
  return p_index_[field(i, j)];
}

}  // namespace wflab::model
