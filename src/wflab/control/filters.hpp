#pragma once
/// @file First-order discrete filters (controllers.md §3.2, Eq. (3.1) and (3.3)): the high-pass
/// s/(s + ω) and the low-pass ω/(s + ω), discretised with Tustin (bilinear) or backward Euler.
/// One recursion for both:
///
///     y_k = a y_{k-1} + b0 x_k + b1 x_{k-1}
///
/// | filter, discretisation | a                  | b0          | b1           |
/// | ---------------------- | ------------------ | ----------- | ------------ |
/// | high-pass, Tustin      | (2 − ωΔt)/(2 + ωΔt) | (1 + a)/2   | −(1 + a)/2   |
/// | low-pass, Tustin       | (2 − ωΔt)/(2 + ωΔt) | (1 − a)/2   | (1 − a)/2    |
/// | high-pass, back. Euler | 1/(1 + ωΔt)        | a           | −a           |
/// | low-pass, back. Euler  | 1/(1 + ωΔt)        | 1 − a       | 0            |
///
/// Tustin maps the continuous frequency ω_c to the discrete one ω_d with
/// ω_c = (2/Δt) tan(ω_d Δt / 2) (frequency warping), so its response at ω_d is exactly the
/// continuous response at ω_c. step() is inline and allocation-free.
#include <complex>
#include <string>
#include <string_view>
#include <vector>

namespace wflab::control {

/// How a continuous first-order filter is discretised.
enum class FilterDiscretization {
  tustin,          ///< bilinear: s = (2/Δt)(1 − z⁻¹)/(1 + z⁻¹)
  backward_euler,  ///< s = (1 − z⁻¹)/Δt
};

/// Config names: "tustin", "backward_euler".
[[nodiscard]] std::string_view to_string(FilterDiscretization d);
/// Every config name, in enum order.
[[nodiscard]] const std::vector<std::string>& filter_discretization_names();

/// y_k = a y_{k-1} + b0 x_k + b1 x_{k-1}; the state is (x_{k-1}, y_{k-1}).
class FirstOrderFilter {
 public:
  /// High-pass s/(s + ω). @pre omega_rad_s > 0, dt_s > 0 (checked, abort otherwise).
  static FirstOrderFilter high_pass(double omega_rad_s, double dt_s, FilterDiscretization d);
  /// Low-pass ω/(s + ω), unit DC gain. @pre omega_rad_s > 0, dt_s > 0 (checked, abort otherwise).
  static FirstOrderFilter low_pass(double omega_rad_s, double dt_s, FilterDiscretization d);

  /// Sets the state: the previous input x_{k-1} and output y_{k-1} (0, 0 after construction).
  void reset(double x_prev = 0.0, double y_prev = 0.0) noexcept {
    x_prev_ = x_prev;
    y_prev_ = y_prev;
  }
  /// Feeds x_k, returns y_k.
  double step(double x) noexcept {
    const double y = a_ * y_prev_ + b0_ * x + b1_ * x_prev_;
    x_prev_ = x;
    y_prev_ = y;
    return y;
  }
  [[nodiscard]] double output() const noexcept { return y_prev_; }

  /// The exact discrete transfer function (b0 + b1 z⁻¹)/(1 − a z⁻¹) at z = e^{iωΔt}.
  [[nodiscard]] std::complex<double> frequency_response(double omega_rad_s) const;

  [[nodiscard]] double a() const noexcept { return a_; }
  [[nodiscard]] double b0() const noexcept { return b0_; }
  [[nodiscard]] double b1() const noexcept { return b1_; }
  [[nodiscard]] double dt_s() const noexcept { return dt_s_; }

 private:
  FirstOrderFilter(double a, double b0, double b1, double dt_s) : a_(a), b0_(b0), b1_(b1), dt_s_(dt_s) {}
  double a_, b0_, b1_, dt_s_;
  double x_prev_ = 0.0;
  double y_prev_ = 0.0;
};

}  // namespace wflab::control
