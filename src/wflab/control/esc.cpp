#include "wflab/control/esc.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "wflab/core/assert.hpp"

namespace wflab::control {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

const std::vector<std::string> kFrequencySetNames = {"spread", "literal", "explicit"};
const std::vector<std::string> kPowerUnitNames = {"W", "MW"};
const std::vector<std::string> kGradientScalingNames = {"two_over_amplitude", "none"};

std::string format_number(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return {buf, res.ptr};
}

// For limits computed from the bounds: 12 significant digits, so 30 deg reads "30".
std::string format_limit(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 12);
  return {buf, res.ptr};
}

std::string format_list(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
  return s;
}

// The value as the user wrote it if it came from the settings, else the number.
std::string value_text(const Settings& s, const std::string& key, const std::string& formatted) {
  return s.has(key) ? s.values().at(key) : formatted;
}

template <class E>
E enum_from(const std::string& name, const std::vector<std::string>& names) {
  const auto it = std::find(names.begin(), names.end(), name);
  return static_cast<E>(it - names.begin());
}

// Range checks of a config that does not depend on the setup (those are in reset()).
void check_config(const EscConfig& c, Settings& s) {
  const auto positive = [&](const std::string& key, double v, const std::string& what) {
    if (!(v > 0) || !std::isfinite(v)) s.add_issue(key, value_text(s, key, format_number(v)), what);
  };
  const auto non_negative = [&](const std::string& key, double v) {
    if (!(v >= 0) || !std::isfinite(v))
      s.add_issue(key, value_text(s, key, format_number(v)), "a finite gain >= 0 (ascent; 0 freezes the channel)");
  };
  positive("amp_yaw_deg", c.amp_yaw_deg, "a yaw dither amplitude > 0 [deg]");
  positive("amp_ct", c.amp_ct, "a C'_T dither amplitude > 0");
  positive("hpf_rad_s", c.hpf_rad_s, "a high-pass cut-off > 0 [rad/s]");
  positive("lpf_rad_s", c.lpf_rad_s, "a low-pass cut-off > 0 [rad/s]");
  non_negative("gain_yaw", c.gain_yaw);
  non_negative("gain_ct", c.gain_ct);
  check_yaw_actuator(c.yaw_actuator, s);

  const std::pair<std::string, const std::vector<double>*> lists[] = {{"freq_yaw_rad_s", &c.freq_yaw_rad_s},
                                                                       {"freq_ct_rad_s", &c.freq_ct_rad_s}};
  if (c.frequency_set == FrequencySet::listed) {
    for (const auto& [key, list] : lists) {
      if (list->empty()) {
        s.add_issue(key, "", "one frequency per turbine [rad/s] (required with frequency_set = explicit)");
        continue;
      }
      for (double w : *list)
        if (!(w > 0) || !std::isfinite(w)) {
          s.add_issue(key, value_text(s, key, format_list(*list)), "frequencies > 0 [rad/s]");
          break;
        }
    }
    if (!c.freq_yaw_rad_s.empty() && !c.freq_ct_rad_s.empty() && c.freq_yaw_rad_s.size() != c.freq_ct_rad_s.size())
      s.add_issue("freq_ct_rad_s", value_text(s, "freq_ct_rad_s", format_list(c.freq_ct_rad_s)),
                  "as many entries as freq_yaw_rad_s (" + std::to_string(c.freq_yaw_rad_s.size()) + ")");
  } else {
    for (const auto& [key, list] : lists)
      if (!list->empty())
        s.add_issue(key, value_text(s, key, format_list(*list)),
                    "no list with frequency_set = " + std::string(to_string(c.frequency_set)) +
                        " (set frequency_set = explicit to give the frequencies)");
  }
}

// Snapped to a 1e-15 rad/s grid (a change of < 1e-15), so that the decimals of the §3.1 table
// come out as the doubles of their text (0.021, not 0.020999999999999998) in code and in results.
std::vector<double> linspace(double lo, double hi, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = n == 1 ? lo : lo + static_cast<double>(i) * (hi - lo) / static_cast<double>(n - 1);
    v[i] = std::round(x * 1e15) / 1e15;
  }
  return v;
}

}  // namespace

std::string_view to_string(FrequencySet s) { return kFrequencySetNames[static_cast<std::size_t>(s)]; }
std::string_view to_string(PowerUnit u) { return kPowerUnitNames[static_cast<std::size_t>(u)]; }
std::string_view to_string(GradientScaling g) { return kGradientScalingNames[static_cast<std::size_t>(g)]; }

EscCoefficients to_coefficients(const EscConfig& c) {
  EscCoefficients k;
  k.amp_yaw = c.amp_yaw_deg * kRadPerDeg;
  k.amp_ct = c.amp_ct;
  k.frequency_set = c.frequency_set;
  k.freq_yaw_rad_s = c.freq_yaw_rad_s;
  k.freq_ct_rad_s = c.freq_ct_rad_s;
  k.hpf_rad_s = c.hpf_rad_s;
  k.lpf_rad_s = c.lpf_rad_s;
  // controllers.md §0.2: γ_deg += k g_deg  <=>  γ_rad += k (π/180)² g_rad, g_rad = (180/π) g_deg.
  k.gain_yaw = c.gain_yaw * kRadPerDeg * kRadPerDeg;
  k.gain_ct = c.gain_ct;
  k.power_per_w = c.power_unit == PowerUnit::mw ? 1e-6 : 1.0;
  k.gradient_scaling = c.gradient_scaling;
  k.filter_discretization = c.filter_discretization;
  return k;
}

std::pair<std::vector<double>, std::vector<double>> dither_frequencies(FrequencySet set, std::size_t n) {
  WFLAB_DEMAND(set != FrequencySet::listed);
  if (set == FrequencySet::spread) return {linspace(0.006, 0.014, n), linspace(0.015, 0.027, n)};
  return {linspace(0.006, 0.014, n), linspace(0.012, 0.028, n)};
}

Esc::Esc(Settings& s) : key_prefix_(s.key_path("")) {
  EscConfig& c = config_;
  c.amp_yaw_deg = s.get_double("amp_yaw_deg", c.amp_yaw_deg);
  c.amp_ct = s.get_double("amp_ct", c.amp_ct);
  c.freq_yaw_rad_s = s.get_double_list("freq_yaw_rad_s", {});
  c.freq_ct_rad_s = s.get_double_list("freq_ct_rad_s", {});
  // Giving the lists without naming the set means the lists.
  const bool lists_given = s.has("freq_yaw_rad_s") || s.has("freq_ct_rad_s");
  c.frequency_set = enum_from<FrequencySet>(
      s.get_choice("frequency_set", lists_given ? "explicit" : "spread", kFrequencySetNames), kFrequencySetNames);
  c.hpf_rad_s = s.get_double("hpf_rad_s", c.hpf_rad_s);
  c.lpf_rad_s = s.get_double("lpf_rad_s", c.lpf_rad_s);
  c.gain_yaw = s.get_double("gain_yaw", c.gain_yaw);
  c.gain_ct = s.get_double("gain_ct", c.gain_ct);
  c.power_unit = enum_from<PowerUnit>(s.get_choice("power_unit", "MW", kPowerUnitNames), kPowerUnitNames);
  c.gradient_scaling = enum_from<GradientScaling>(
      s.get_choice("gradient_scaling", "two_over_amplitude", kGradientScalingNames), kGradientScalingNames);
  c.filter_discretization = enum_from<FilterDiscretization>(
      s.get_choice("filter_discretization", "tustin", filter_discretization_names()), filter_discretization_names());
  c.yaw_actuator.rate_limit_deg_s = s.get_double("yaw_rate_limit_deg_s", c.yaw_actuator.rate_limit_deg_s);
  c.yaw_actuator.dead_band_deg = s.get_double("yaw_dead_band_deg", c.yaw_actuator.dead_band_deg);
  check_config(c, s);
  coeff_ = to_coefficients(c);
}

Esc::Esc(const EscConfig& config) : config_(config) {
  Settings s("esc");
  check_config(config_, s);
  s.finish();
  coeff_ = to_coefficients(config_);
}

Esc::Esc(const EscCoefficients& k) : coeff_(k) {
  EscConfig& c = config_;
  c.amp_yaw_deg = k.amp_yaw * kDegPerRad;
  c.amp_ct = k.amp_ct;
  c.frequency_set = k.frequency_set;
  c.freq_yaw_rad_s = k.freq_yaw_rad_s;
  c.freq_ct_rad_s = k.freq_ct_rad_s;
  c.hpf_rad_s = k.hpf_rad_s;
  c.lpf_rad_s = k.lpf_rad_s;
  c.gain_yaw = k.gain_yaw * kDegPerRad * kDegPerRad;
  c.gain_ct = k.gain_ct;
  c.gradient_scaling = k.gradient_scaling;
  c.filter_discretization = k.filter_discretization;
  Settings s("esc");
  if (k.power_per_w == 1.0)
    c.power_unit = PowerUnit::w;
  else if (k.power_per_w == 1e-6)
    c.power_unit = PowerUnit::mw;
  else
    s.add_issue("power_per_w", format_number(k.power_per_w), "1 (W) or 1e-6 (MW)");
  check_config(c, s);
  s.finish();
}

void Esc::reset(const ControlSetup& setup) {
  WFLAB_DEMAND(setup.dt_s > 0);
  n_ = setup.n_turbines;
  bounds_ = setup.bounds;
  dt_s_ = setup.dt_s;

  std::vector<ConfigIssue> issues;
  if (coeff_.frequency_set == FrequencySet::listed) {
    omega_yaw_ = coeff_.freq_yaw_rad_s;
    omega_ct_ = coeff_.freq_ct_rad_s;
    for (const auto& [key, list] : {std::pair{"freq_yaw_rad_s", &omega_yaw_}, std::pair{"freq_ct_rad_s", &omega_ct_}})
      if (list->size() != n_)
        issues.push_back({key_prefix_ + key, format_list(*list),
                          "one frequency per turbine: " + std::to_string(n_) + " values for this farm (got " +
                              std::to_string(list->size()) + ")"});
  } else {
    std::tie(omega_yaw_, omega_ct_) = dither_frequencies(coeff_.frequency_set, n_);
  }
  const double nyquist = std::numbers::pi / dt_s_;
  for (const auto& [key, list] : {std::pair{"freq_yaw_rad_s", &omega_yaw_}, std::pair{"freq_ct_rad_s", &omega_ct_}})
    for (double w : *list)
      if (w >= nyquist) {
        issues.push_back({key_prefix_ + key, format_list(*list),
                          "frequencies below the Nyquist frequency pi/dt = " + format_limit(nyquist) + " rad/s"});
        break;
      }
  if (!(2 * coeff_.amp_ct < bounds_.ct_max - bounds_.ct_min))
    issues.push_back({key_prefix_ + "amp_ct", format_number(config_.amp_ct),
                      "an amplitude < half the C'_T range (" + format_limit(0.5 * (bounds_.ct_max - bounds_.ct_min)) +
                          "), so that estimate ± amplitude fits inside the bounds"});
  if (!(2 * coeff_.amp_yaw < bounds_.yaw_max - bounds_.yaw_min))
    issues.push_back({key_prefix_ + "amp_yaw_deg", format_number(config_.amp_yaw_deg),
                      "an amplitude < half the yaw range (" +
                          format_limit(0.5 * (bounds_.yaw_max - bounds_.yaw_min) * kDegPerRad) +
                          " deg), so that estimate ± amplitude fits inside the bounds"});
  if (!issues.empty()) throw ConfigError(std::move(issues));

  ct_lo_ = bounds_.ct_min + coeff_.amp_ct;
  ct_hi_ = bounds_.ct_max - coeff_.amp_ct;
  yaw_lo_ = bounds_.yaw_min + coeff_.amp_yaw;
  yaw_hi_ = bounds_.yaw_max - coeff_.amp_yaw;
  const bool scaled = coeff_.gradient_scaling == GradientScaling::two_over_amplitude;
  scale_ct_ = scaled ? 2.0 / coeff_.amp_ct : 1.0;
  scale_yaw_ = scaled ? 2.0 / coeff_.amp_yaw : 1.0;

  hpf_ = FirstOrderFilter::high_pass(coeff_.hpf_rad_s, dt_s_, coeff_.filter_discretization);
  const auto lpf = FirstOrderFilter::low_pass(coeff_.lpf_rad_s, dt_s_, coeff_.filter_discretization);
  lpf_ct_.assign(n_, lpf);
  lpf_yaw_.assign(n_, lpf);

  const bool have_initial = setup.initial_commands.ct_prime.size() == n_ && setup.initial_commands.yaw.size() == n_;
  est_ct_.assign(n_, 2.0);
  est_yaw_.assign(n_, 0.0);
  if (have_initial) {
    est_ct_ = setup.initial_commands.ct_prime;
    est_yaw_ = setup.initial_commands.yaw;
  }
  for (double& x : est_ct_) x = std::clamp(x, ct_lo_, ct_hi_);
  for (double& x : est_yaw_) x = std::clamp(x, yaw_lo_, yaw_hi_);
  grad_ct_.assign(n_, 0.0);
  grad_yaw_.assign(n_, 0.0);
  dither_ct_.assign(n_, 0.0);
  dither_yaw_.assign(n_, 0.0);
  commands_ = {est_ct_, est_yaw_};
  yaw_drive_.reset(config_.yaw_actuator, dt_s_, n_);
  previous_yaw_ = commands_.yaw;
  started_ = false;
  last_k_ = 0;
}

const model::TurbineCommands& Esc::step(const Measurements& m) {
  WFLAB_DEMAND(commands_.ct_prime.size() == n_ && m.power_w.size() == n_);
  WFLAB_DEMAND(!started_ || m.k == last_k_ + 1);
  const double p = m.total_power_w() * coeff_.power_per_w;
  if (!started_) {
    hpf_.reset(p, 0.0);  // P_{-2} := P_{-1}, η = 0: no start-up transient
    started_ = true;
  }
  last_k_ = m.k;
  const double eta = hpf_.step(p);
  const double t = static_cast<double>(m.k) * dt_s_;
  for (std::size_t i = 0; i < n_; ++i) {
    // dither_*_[i] still holds sin(ω t_{k-1}), the dither of the command that produced P_{k-1}.
    grad_ct_[i] = scale_ct_ * lpf_ct_[i].step(eta * dither_ct_[i]);
    est_ct_[i] = std::clamp(est_ct_[i] + coeff_.gain_ct * grad_ct_[i], ct_lo_, ct_hi_);
    dither_ct_[i] = std::sin(omega_ct_[i] * t);
    // est ± A is inside the bounds up to the rounding of (hi − A) + A; clamp that away.
    commands_.ct_prime[i] = std::clamp(est_ct_[i] + coeff_.amp_ct * dither_ct_[i], bounds_.ct_min, bounds_.ct_max);

    grad_yaw_[i] = scale_yaw_ * lpf_yaw_[i].step(eta * dither_yaw_[i]);
    est_yaw_[i] = std::clamp(est_yaw_[i] + coeff_.gain_yaw * grad_yaw_[i], yaw_lo_, yaw_hi_);
    dither_yaw_[i] = std::sin(omega_yaw_[i] * t);
    commands_.yaw[i] = std::clamp(est_yaw_[i] + coeff_.amp_yaw * dither_yaw_[i], bounds_.yaw_min, bounds_.yaw_max);
  }
  if (config_.yaw_actuator.active()) {
    yaw_wanted_ = commands_.yaw;
    const std::vector<double>& from = m.applied != nullptr ? m.applied->yaw : previous_yaw_;
    yaw_drive_.apply(yaw_wanted_, from, commands_.yaw);
    previous_yaw_ = commands_.yaw;
  }
  return commands_;
}

std::vector<std::string> Esc::signal_names() const {
  const std::string unit(to_string(config_.power_unit));
  std::vector<std::string> names;
  names.reserve(4 * n_);
  for (std::size_t i = 1; i <= n_; ++i) names.push_back("esc_CT_hat_" + std::to_string(i));
  for (std::size_t i = 1; i <= n_; ++i) names.push_back("esc_yaw_hat_" + std::to_string(i) + "_deg");
  for (std::size_t i = 1; i <= n_; ++i) names.push_back("esc_grad_CT_" + std::to_string(i) + "_" + unit);
  for (std::size_t i = 1; i <= n_; ++i) names.push_back("esc_grad_yaw_" + std::to_string(i) + "_" + unit + "_per_deg");
  return names;
}

void Esc::signals(std::span<double> out) const {
  WFLAB_DEMAND(out.size() == 4 * n_);
  for (std::size_t i = 0; i < n_; ++i) {
    out[i] = est_ct_[i];
    out[n_ + i] = est_yaw_[i] * kDegPerRad;
    out[2 * n_ + i] = grad_ct_[i];
    out[3 * n_ + i] = grad_yaw_[i] * kRadPerDeg;  // per rad -> per deg
  }
}

MetricsHint Esc::metrics_hint() const {
  // Fixed step counts, as §5 states them for Δt = 1 s and the paper's frequencies (a common
  // period of 2π/0.0005 s; 2π/0.006 s for the slowest dither), scaled for another Δt.
  const auto steps = [&](double seconds) { return std::max(1L, std::lround(seconds / dt_s_)); };
  return {steps(12566.0), steps(1047.0), {steps(1047.0)}};
}

nlohmann::json Esc::config_json() const {
  const EscConfig& c = config_;
  nlohmann::json j = {{"amp_yaw_deg", c.amp_yaw_deg},
                      {"amp_ct", c.amp_ct},
                      {"frequency_set", to_string(c.frequency_set)},
                      {"freq_yaw_rad_s", c.freq_yaw_rad_s},
                      {"freq_ct_rad_s", c.freq_ct_rad_s},
                      {"hpf_rad_s", c.hpf_rad_s},
                      {"lpf_rad_s", c.lpf_rad_s},
                      {"gain_yaw", c.gain_yaw},
                      {"gain_ct", c.gain_ct},
                      {"power_unit", to_string(c.power_unit)},
                      {"gradient_scaling", to_string(c.gradient_scaling)},
                      {"filter_discretization", to_string(c.filter_discretization)},
                      {"yaw_rate_limit_deg_s", c.yaw_actuator.rate_limit_deg_s},
                      {"yaw_dead_band_deg", c.yaw_actuator.dead_band_deg}};
  // The frequencies actually used (known once reset() has seen the number of turbines).
  j["resolved_freq_yaw_rad_s"] = omega_yaw_;
  j["resolved_freq_ct_rad_s"] = omega_ct_;
  return j;
}

}  // namespace wflab::control
