#include "wflab/estimation/localization.hpp"

#include <cmath>

namespace wflab::estimation {

double gaspari_cohn(double distance_m, double length_m) noexcept {
  if (!(length_m > 0.0)) return 1.0;
  const double z = std::abs(distance_m) / length_m;
  if (z <= 1.0) {
    const double z2 = z * z, z3 = z2 * z;
    return -0.25 * z3 * z2 + 0.5 * z2 * z2 + 0.625 * z3 - (5.0 / 3.0) * z2 + 1.0;
  }
  if (z <= 2.0) {
    const double z2 = z * z, z3 = z2 * z;
    return z3 * z2 / 12.0 - 0.5 * z2 * z2 + 0.625 * z3 + (5.0 / 3.0) * z2 - 5.0 * z + 4.0 - 2.0 / (3.0 * z);
  }
  return 0.0;
}

}  // namespace wflab::estimation
