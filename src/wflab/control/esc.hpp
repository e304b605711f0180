#pragma once
/// @file Extremum seeking control (controllers.md §3; [BENCH] §3.3, Eq. (14)–(15)).
#include <string>
#include <vector>

#include "wflab/control/controller.hpp"
#include "wflab/control/yaw_actuator.hpp"
#include "wflab/control/filters.hpp"
#include "wflab/control/settings.hpp"

namespace wflab::control {

/// How the dither frequencies are assigned to the turbines (controllers.md §3.1).
enum class FrequencySet {
  spread,    ///< ω_γ,i = linspace(0.006, 0.014, N), ω_ν,i = linspace(0.015, 0.027, N) [rad/s]
             ///< (N = 9: the table of §3.1); all 2N channels distinct for every N
  literal,   ///< ω_γ,i = linspace(0.006, 0.014, N), ω_ν,i = linspace(0.012, 0.028, N): the
             ///< paper's ranges read literally; for N = 9 two C'_T channels sit on two yaw channels
  listed,    ///< config name "explicit": freq_yaw_rad_s and freq_ct_rad_s, one entry per turbine
};

/// Unit of the power that enters the high-pass filter (and so of the gradient estimates).
enum class PowerUnit { w, mw };

/// Scaling of the filtered demodulated signal z into the gradient estimate ĝ.
enum class GradientScaling {
  two_over_amplitude,  ///< ĝ = (2/A) z: for a static map with slope s, ĝ → s (§3.2 item 4)
  none,                ///< ĝ = z (→ (A/2) s)
};

/// ESC settings in config units (degrees, MW by default). Defaults: controllers.md §7.
struct EscConfig {
  double amp_yaw_deg = 2.0;  ///< A_γ, yaw dither amplitude [deg]
  double amp_ct = 0.05;      ///< A_ν, C'_T dither amplitude [-]
  FrequencySet frequency_set = FrequencySet::spread;
  std::vector<double> freq_yaw_rad_s;  ///< ω_γ,i [rad/s], only with frequency_set = explicit
  std::vector<double> freq_ct_rad_s;   ///< ω_ν,i [rad/s], only with frequency_set = explicit
  double hpf_rad_s = 0.002;  ///< ω_h, high-pass cut-off [rad/s]
  double lpf_rad_s = 0.002;  ///< ω_l, low-pass cut-off [rad/s]
  /// k_γ: γ̂ [deg] += k_γ ĝ_γ [power unit/deg] every step, so [deg² per power unit]
  /// (controllers.md §0.2: per degree; inside, k_γ (π/180)² per rad²).
  double gain_yaw = 5e-3;
  double gain_ct = 5e-4;  ///< k_ν: ν̂ += k_ν ĝ_ν [power unit per unit C'_T] every step
  PowerUnit power_unit = PowerUnit::mw;
  GradientScaling gradient_scaling = GradientScaling::two_over_amplitude;
  FilterDiscretization filter_discretization = FilterDiscretization::tustin;
  /// Extension (issue 25): the controller's own yaw drive between its yaw command γ̂ + A sin(ωt)
  /// and the returned command (control/yaw_actuator.hpp; keys yaw_rate_limit_deg_s,
  /// yaw_dead_band_deg; 0 = none, the default: then the loop is the paper's bit for bit). The
  /// demodulation still assumes the dither it asked for, so a drive that cuts it also cuts the
  /// gradient estimate: that is the trade-off to measure.
  YawActuatorConfig yaw_actuator;
};

/// The same settings in wflab's internal units (radians, power unit per W), i.e. the numbers the
/// loop actually uses. to_coefficients() applies the conversions of controllers.md §0.2.
struct EscCoefficients {
  double amp_yaw = 0.0;   ///< A_γ [rad]
  double amp_ct = 0.0;    ///< A_ν [-]
  FrequencySet frequency_set = FrequencySet::spread;
  std::vector<double> freq_yaw_rad_s;
  std::vector<double> freq_ct_rad_s;
  double hpf_rad_s = 0.0;
  double lpf_rad_s = 0.0;
  double gain_yaw = 0.0;      ///< k_γ,rad = k_γ (π/180)²: γ̂ [rad] += k_γ,rad ĝ_γ [power unit/rad]
  double gain_ct = 0.0;       ///< k_ν
  double power_per_w = 1e-6;  ///< power unit per W (1e-6 for MW, 1 for W)
  GradientScaling gradient_scaling = GradientScaling::two_over_amplitude;
  FilterDiscretization filter_discretization = FilterDiscretization::tustin;
};

/// Degrees -> radians, MW -> scale factor (controllers.md §0.2). @pre c passed validation.
[[nodiscard]] EscCoefficients to_coefficients(const EscConfig& c);

/// The dither frequencies of N turbines, (yaw, C'_T) [rad/s], for frequency_set spread or
/// literal (linspace(lo, hi, N) = lo + (i − 1)(hi − lo)/(N − 1); N = 1 gives lo).
/// @pre set != listed, n >= 1.
[[nodiscard]] std::pair<std::vector<double>, std::vector<double>> dither_frequencies(FrequencySet set, std::size_t n);

/// Extremum seeking control of total farm power, one channel per turbine input
/// (controllers.md §3.2). Model-free: update() uses only the measured powers.
///
/// At call k, with P_{k−1} the total power of the step that used q_{k−1} (in MW by default):
///
///     η  = HPF(P)                          high-pass s/(s + ω_h)                      (3.1)
///     ξ_i = η sin(ω_i t_{k−1})             demodulate with the dither applied then     (3.2)
///     z_i = LPF_i(ξ_i)                     low-pass ω_l/(s + ω_l)                      (3.3)
///     ĝ_i = (2/A) z_i                      gradient estimate, ascent on total power
///     x̂_i ← Π_[lo + A, hi − A](x̂_i + k ĝ_i)   projected integrator                    (3.4)
///     q_i,k = x̂_i + A sin(ω_i t_k)        dithered command (inside [lo, hi])
///
/// for each of the 2N channels x = ν (C'_T) and γ (yaw), with t_k = k Δt (k from Measurements,
/// 0 at the start of optimisation: zero-phase sines, nothing random). The filters are
/// Tustin-discretised by default. The estimates start at the initial commands q_{−1} of the
/// setup (projected into the shrunk box; greedy ν̂ = 2, γ̂ = 0 in the paper's setup) and the
/// high-pass filter starts with P_{−2} := P_{−1} = the first measured power, η = 0, so there is
/// no start-up transient. Inside, yaw is in radians: A_γ and k_γ are converted once
/// (to_coefficients()).
///
/// step() does not allocate; update() returns a copy of the commands (the interface returns by
/// value: two vector allocations).
class Esc final : public Controller {
 public:
  /// Reads the keys of EscConfig (config names: frequency_set = spread | literal | explicit,
  /// power_unit = W | MW, gradient_scaling = two_over_amplitude | none, filter_discretization =
  /// tustin | backward_euler, lists as comma-separated text); problems go to `settings`.
  explicit Esc(Settings& settings);
  /// @throws ConfigError (every problem, key "esc.<field>") if `config` is invalid.
  explicit Esc(const EscConfig& config);
  /// Built from internal-unit coefficients directly (for the degree/radian equivalence test of
  /// controllers.md §0.2). @throws ConfigError if the equivalent EscConfig is invalid.
  explicit Esc(const EscCoefficients& coefficients);

  [[nodiscard]] std::string_view name() const override { return "esc"; }
  [[nodiscard]] bool needs_flow_estimate() const override { return false; }
  /// @throws ConfigError if an explicit frequency list does not have one entry per turbine, a
  /// frequency is at or above the Nyquist frequency π/Δt, or 2A does not fit inside the bounds.
  void reset(const ControlSetup& setup) override;
  model::TurbineCommands update(const Measurements& m) override { return step(m); }
  /// The loop of the class comment; allocation-free.
  /// @pre reset() was called; m.k is one more than at the previous call (checked, abort otherwise).
  const model::TurbineCommands& step(const Measurements& m);

  /// CT_hat_i, yaw_hat_i_deg, grad_CT_i_<unit>, grad_yaw_i_<unit>_per_deg (prefixed "esc_"), i = 1..N.
  [[nodiscard]] std::vector<std::string> signal_names() const override;
  void signals(std::span<double> out) const override;
  [[nodiscard]] nlohmann::json config_json() const override;
  /// controllers.md §5: P̄_final over one common dither period (12 566 s), settling on a 1047 s
  /// moving average (one period of the slowest dither), the gain over 1047 s also reported.
  [[nodiscard]] MetricsHint metrics_hint() const override;

  [[nodiscard]] const EscConfig& config() const noexcept { return config_; }
  [[nodiscard]] const EscCoefficients& coefficients() const noexcept { return coeff_; }
  /// Estimates ν̂, γ̂ [rad] and gradient estimates ĝ_ν [unit], ĝ_γ [unit/rad] after the last step.
  [[nodiscard]] const std::vector<double>& ct_estimate() const noexcept { return est_ct_; }
  [[nodiscard]] const std::vector<double>& yaw_estimate() const noexcept { return est_yaw_; }
  [[nodiscard]] const std::vector<double>& ct_gradient() const noexcept { return grad_ct_; }
  [[nodiscard]] const std::vector<double>& yaw_gradient() const noexcept { return grad_yaw_; }
  /// The resolved dither frequencies [rad/s] (after reset()).
  [[nodiscard]] const std::vector<double>& yaw_frequencies() const noexcept { return omega_yaw_; }
  [[nodiscard]] const std::vector<double>& ct_frequencies() const noexcept { return omega_ct_; }

 private:
  EscConfig config_;
  EscCoefficients coeff_;
  std::string key_prefix_ = "esc.";

  std::size_t n_ = 0;
  Bounds bounds_;
  double dt_s_ = 1.0;
  double ct_lo_ = 0, ct_hi_ = 0, yaw_lo_ = 0, yaw_hi_ = 0;  // projection box of the estimates
  double scale_ct_ = 0, scale_yaw_ = 0;                    // ĝ = scale z
  std::vector<double> omega_ct_, omega_yaw_;
  FirstOrderFilter hpf_ = FirstOrderFilter::high_pass(1.0, 1.0, FilterDiscretization::tustin);
  std::vector<FirstOrderFilter> lpf_ct_, lpf_yaw_;
  std::vector<double> est_ct_, est_yaw_, grad_ct_, grad_yaw_;
  std::vector<double> dither_ct_, dither_yaw_;  // sin(ω t_{k-1}): the dither of the last command
  model::TurbineCommands commands_;
  YawActuator yaw_drive_;
  std::vector<double> yaw_wanted_;    // the loop's yaw command before the drive
  std::vector<double> previous_yaw_;  // the last returned yaw (the drive's position without m.applied)
  bool started_ = false;
  long last_k_ = 0;
};

[[nodiscard]] std::string_view to_string(FrequencySet s);
[[nodiscard]] std::string_view to_string(PowerUnit u);
[[nodiscard]] std::string_view to_string(GradientScaling g);

}  // namespace wflab::control
