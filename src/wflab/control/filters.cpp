#include "wflab/control/filters.hpp"

#include <cmath>
#include <string>

#include "wflab/core/assert.hpp"

namespace wflab::control {

std::string_view to_string(FilterDiscretization d) {
  switch (d) {
    case FilterDiscretization::tustin: return "tustin";
    case FilterDiscretization::backward_euler: return "backward_euler";
  }
  return "?";
}

const std::vector<std::string>& filter_discretization_names() {
  static const std::vector<std::string> names = {"tustin", "backward_euler"};
  return names;
}

FirstOrderFilter FirstOrderFilter::high_pass(double omega_rad_s, double dt_s, FilterDiscretization d) {
  WFLAB_DEMAND(omega_rad_s > 0 && dt_s > 0 && std::isfinite(omega_rad_s) && std::isfinite(dt_s));
  const double w = omega_rad_s * dt_s;
  if (d == FilterDiscretization::tustin) {
    const double a = (2.0 - w) / (2.0 + w);
    const double g = 2.0 / (2.0 + w);  // = (1 + a)/2, written without the cancellation
    return {a, g, -g, dt_s};
  }
  const double a = 1.0 / (1.0 + w);
  return {a, a, -a, dt_s};
}

FirstOrderFilter FirstOrderFilter::low_pass(double omega_rad_s, double dt_s, FilterDiscretization d) {
  WFLAB_DEMAND(omega_rad_s > 0 && dt_s > 0 && std::isfinite(omega_rad_s) && std::isfinite(dt_s));
  const double w = omega_rad_s * dt_s;
  if (d == FilterDiscretization::tustin) {
    const double a = (2.0 - w) / (2.0 + w);
    const double g = w / (2.0 + w);  // = (1 − a)/2, without the cancellation of 1 − a
    return {a, g, g, dt_s};
  }
  const double a = 1.0 / (1.0 + w);
  return {a, w / (1.0 + w), 0.0, dt_s};
}

std::complex<double> FirstOrderFilter::frequency_response(double omega_rad_s) const {
  const std::complex<double> zinv = std::polar(1.0, -omega_rad_s * dt_s_);
  return (b0_ + b1_ * zinv) / (1.0 - a_ * zinv);
}

}  // namespace wflab::control
