// ESC (controllers.md §3) and its filters: analytic filter responses, gradient estimates on
// static power maps, projection, the degree/radian equivalence of §0.2, config errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <functional>
#include <new>
#include <numbers>
#include <string>
#include <vector>

#include "wflab/control/esc.hpp"
#include "wflab/control/filters.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/core/error.hpp"
#include "wflab/io/controller_config.hpp"

using namespace wflab;
using control::ControlSetup;
using control::Esc;
using control::EscCoefficients;
using control::EscConfig;
using control::FilterDiscretization;
using control::FirstOrderFilter;
using control::FrequencySet;
using control::Measurements;
using control::Settings;

// Counts heap allocations, for the allocation-free check of Esc::step (not under ASan, which
// owns operator new).
#if !defined(__SANITIZE_ADDRESS__)
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// GCC sees free() of a pointer that came from operator new; here that is the point.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
#define WFLAB_COUNT_ALLOCATIONS 1
#endif

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------------------------------------
// Filters

std::complex<double> continuous_high_pass(double omega, double wc) {
  const std::complex<double> s(0.0, omega);
  return s / (s + wc);
}
std::complex<double> continuous_low_pass(double omega, double wc) {
  const std::complex<double> s(0.0, omega);
  return wc / (s + wc);
}

TEST(Filters, TustinCoefficientsAreThoseOfSpecEquations31And33) {
  const auto h = FirstOrderFilter::high_pass(0.002, 1.0, FilterDiscretization::tustin);
  const auto l = FirstOrderFilter::low_pass(0.002, 1.0, FilterDiscretization::tustin);
  EXPECT_NEAR(h.a(), 0.998001998001998, 1e-15);
  EXPECT_NEAR(h.b0(), 0.999000999000999, 1e-15);
  EXPECT_DOUBLE_EQ(h.b1(), -h.b0());
  EXPECT_DOUBLE_EQ(l.a(), h.a());
  EXPECT_NEAR(l.b0(), 0.000999000999000999, 1e-18);
  EXPECT_DOUBLE_EQ(l.b1(), l.b0());
}

// Unit step at k = 0 (x_{-1} = 0): the closed forms of the four recursions, and the continuous
// responses e^{-ωt}, 1 − e^{-ωt} (Tustin's matches them half a step later, to O((ωΔt)²)).
TEST(Filters, StepResponsesMatchClosedFormsAndContinuousFilters) {
  for (double dt : {1.0, 0.5}) {
    const double w = 0.002, wd = w * dt;
    auto th = FirstOrderFilter::high_pass(w, dt, FilterDiscretization::tustin);
    auto tl = FirstOrderFilter::low_pass(w, dt, FilterDiscretization::tustin);
    auto bh = FirstOrderFilter::high_pass(w, dt, FilterDiscretization::backward_euler);
    auto bl = FirstOrderFilter::low_pass(w, dt, FilterDiscretization::backward_euler);
    const double at = (2 - wd) / (2 + wd), ab = 1 / (1 + wd);
    for (int k = 0; k < 3000; ++k) {
      const double kk = k;
      const double yth = th.step(1.0), ytl = tl.step(1.0), ybh = bh.step(1.0), ybl = bl.step(1.0);
      // (rounding of the coefficients accumulates by ~1e-16 per step)
      EXPECT_NEAR(yth, (1 + at) / 2 * std::pow(at, kk), 1e-12) << k;
      EXPECT_NEAR(ytl, 1 - (1 + at) / 2 * std::pow(at, kk), 1e-12) << k;
      EXPECT_NEAR(ybh, std::pow(ab, kk + 1), 1e-12) << k;
      EXPECT_NEAR(ybl, 1 - std::pow(ab, kk + 1), 1e-12) << k;
      const double t_mid = (kk + 0.5) * dt;
      EXPECT_NEAR(yth, std::exp(-w * t_mid), wd * wd) << k;
      EXPECT_NEAR(ytl, 1 - std::exp(-w * t_mid), wd * wd) << k;
      // Backward Euler is first order: a lag of one step.
      EXPECT_NEAR(ybh, std::exp(-w * (kk + 1) * dt), wd) << k;
    }
  }
}

// Steady-state response to sin(ω t_k), fitted by least squares on sin and cos, against the exact
// discrete transfer function; the latter against the continuous one at the Tustin-warped
// frequency (identity) and at the same frequency (differs by the warping only).
TEST(Filters, TustinFrequencyResponseMatchesDiscreteAndWarpedContinuous) {
  const double dt = 1.0, wc = 0.002;
  for (bool high : {true, false}) {
    for (double omega : {0.0005, 0.002, 0.006, 0.014, 0.027, 0.3, 2.0}) {
      auto f = high ? FirstOrderFilter::high_pass(wc, dt, FilterDiscretization::tustin)
                    : FirstOrderFilter::low_pass(wc, dt, FilterDiscretization::tustin);
      const long settle = 25000;  // a^k < 1e-21
      const long fit = 20000;
      double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
      for (long k = 0; k < settle + fit; ++k) {
        const double t = static_cast<double>(k) * dt;
        const double y = f.step(std::sin(omega * t));
        if (k < settle) continue;
        const double s = std::sin(omega * t), c = std::cos(omega * t);
        ss += s * s, sc += s * c, cc += c * c, ys += y * s, yc += y * c;
      }
      const double det = ss * cc - sc * sc;
      const double p = (ys * cc - yc * sc) / det, q = (yc * ss - ys * sc) / det;
      const std::complex<double> measured(p, q);  // y = p sin + q cos = Im(H e^{iωt}), H = p + i q
      const std::complex<double> discrete = f.frequency_response(omega);
      EXPECT_NEAR(std::abs(measured - discrete), 0.0, 1e-10) << (high ? "hpf " : "lpf ") << omega;

      const double warped = 2.0 / dt * std::tan(omega * dt / 2.0);
      const auto cont_warped = high ? continuous_high_pass(warped, wc) : continuous_low_pass(warped, wc);
      EXPECT_NEAR(std::abs(discrete - cont_warped), 0.0, 1e-13) << omega;

      const auto cont = high ? continuous_high_pass(omega, wc) : continuous_low_pass(omega, wc);
      // |H_c(iω') − H_c(iω)| <= max|dH_c/dω| |ω' − ω| with |dH/dω| <= 1/ω_c for both filters, and
      // ω' − ω ≈ ω³Δt²/12: at the ESC frequencies (≤ 0.03 rad/s) the warping is below 1e-4.
      const double bound = (warped - omega) / wc;
      EXPECT_LE(std::abs(discrete - cont), bound + 1e-15) << omega;
      if (omega <= 0.03) {
        EXPECT_LT(std::abs(discrete - cont), 1e-4) << omega;
        EXPECT_NEAR(std::arg(discrete), std::arg(cont), 1e-4) << omega;
        EXPECT_NEAR(std::abs(discrete), std::abs(cont), 1e-4) << omega;
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// ESC on static maps

ControlSetup setup_for(std::size_t n) {
  ControlSetup s;
  s.n_turbines = n;
  s.dt_s = 1.0;
  s.initial_commands = model::TurbineCommands::uniform(n, 2.0, 0.0);
  return s;
}

// Power of each turbine [W] as a function of the applied commands.
using PowerMap = std::function<void(const model::TurbineCommands&, std::vector<double>&)>;
// Called after every update with (k, q_k, controller).
using Observer = std::function<void(long, const model::TurbineCommands&, const Esc&)>;

// The timeline of controllers.md §0.1 on a static map: call k gets P_{k-1} = map(q_{k-1}).
void run_on_map(Esc& esc, const ControlSetup& setup, long steps, const PowerMap& map, const Observer& observe) {
  esc.reset(setup);
  model::TurbineCommands q = setup.initial_commands;
  std::vector<double> p(setup.n_turbines);
  map(q, p);
  for (long k = 0; k < steps; ++k) {
    const Measurements m{k, static_cast<double>(k) * setup.dt_s, p, &q, nullptr};
    q = esc.update(m);
    observe(k, q, esc);
    map(q, p);
  }
}

// P_i = P0 + s_ct,i (ν_i − 2) + s_yaw,i γ_i[deg], in MW.
PowerMap linear_map(std::vector<double> s_ct, std::vector<double> s_yaw_per_deg) {
  return [s_ct, s_yaw_per_deg](const model::TurbineCommands& q, std::vector<double>& p) {
    for (std::size_t i = 0; i < p.size(); ++i)
      p[i] = 1e6 * (2.0 + s_ct[i] * (q.ct_prime[i] - 2.0) + s_yaw_per_deg[i] * q.yaw[i] / kDeg);
  };
}

// For P = P0 + s A sin(ω t), the high-passed power is s A |H| sin(ωt + φ), and its demodulated
// mean (s A/2) Re H: so ĝ = (2/A) z → s Re H(e^{iωΔt}), which is s ω²/(ω² + ω_h²) up to warping
// (0.90 s at 0.006 rad/s, 0.98 s at 0.014 rad/s). The spec's "ĝ → s" ignores this HPF phase.
double hpf_bias(double omega) {
  return FirstOrderFilter::high_pass(0.002, 1.0, FilterDiscretization::tustin).frequency_response(omega).real();
}

TEST(Esc, GradientEstimatesOfAStaticMapTendToTheSlopes) {
  const std::size_t n = 3;
  const std::vector<double> s_ct = {0.8, -0.3, 0.5}, s_yaw = {0.01, -0.02, 0.005};  // MW, MW/deg
  EscConfig c;
  c.gain_yaw = 0;  // hold the operating point: the map is linear anyway, this keeps q in range
  c.gain_ct = 0;
  Esc esc(c);
  // One common period of the resolved frequencies (0.006, 0.010, 0.014 | 0.015, 0.021, 0.027):
  // all are multiples of 0.001 rad/s -> 2π/0.001 s. Average the estimates over the last one.
  const long period = 6283, steps = 8 * period;
  std::vector<double> mean_ct(n, 0), mean_yaw(n, 0);
  run_on_map(esc, setup_for(n), steps, linear_map(s_ct, s_yaw), [&](long k, const auto&, const Esc& e) {
    if (k < steps - period) return;
    for (std::size_t i = 0; i < n; ++i) {
      mean_ct[i] += e.ct_gradient()[i] / period;
      mean_yaw[i] += e.yaw_gradient()[i] * kDeg / period;  // per rad -> per deg
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    const double expect_ct = s_ct[i] * hpf_bias(esc.ct_frequencies()[i]);
    const double expect_yaw = s_yaw[i] * hpf_bias(esc.yaw_frequencies()[i]);
    EXPECT_NEAR(mean_ct[i], expect_ct, 2e-3 * std::abs(s_ct[i])) << "CT " << i + 1;
    EXPECT_NEAR(mean_yaw[i], expect_yaw, 2e-3 * std::abs(s_yaw[i])) << "yaw " << i + 1;
    // ... which is within 10 % of the slope itself.
    EXPECT_NEAR(mean_ct[i], s_ct[i], 0.1 * std::abs(s_ct[i]));
    EXPECT_NEAR(mean_yaw[i], s_yaw[i], 0.1 * std::abs(s_yaw[i]));
  }
}

// One turbine, one channel excited: nothing to cross-talk with, the estimate itself (not only
// its mean) converges, up to the 2ω ripple that the LPF passes with gain ω_l/2ω.
TEST(Esc, SingleChannelEstimateConvergesWithBoundedRipple) {
  EscConfig c;
  c.gain_yaw = 0;
  c.gain_ct = 0;
  c.amp_ct = 1e-9;  // essentially no C'_T excitation
  Esc esc(c);
  const double s = 0.02;  // MW/deg
  double lo = 1e9, hi = -1e9;
  run_on_map(esc, setup_for(1), 30000, linear_map({0.0}, {s}), [&](long k, const auto&, const Esc& e) {
    if (k < 25000) return;
    lo = std::min(lo, e.yaw_gradient()[0] * kDeg);
    hi = std::max(hi, e.yaw_gradient()[0] * kDeg);
  });
  const double w = esc.yaw_frequencies()[0];  // 0.006
  const double ripple = s * std::abs(std::complex<double>(FirstOrderFilter::low_pass(0.002, 1.0, FilterDiscretization::tustin)
                                                              .frequency_response(2 * w))) *
                        std::abs(FirstOrderFilter::high_pass(0.002, 1.0, FilterDiscretization::tustin).frequency_response(w));
  EXPECT_NEAR(0.5 * (lo + hi), s * hpf_bias(w), 1e-3 * s);
  EXPECT_NEAR(0.5 * (hi - lo), ripple, 0.02 * ripple);
}

// The integrator against controllers.md §3.2 written out here, independently of Esc and of
// FirstOrderFilter: from the measured total power alone, the Tustin high-pass (3.1) with
// a_h = (2 − ω_h)/(2 + ω_h), demodulation with the dither of the previous command (3.2), the
// Tustin low-pass (3.3), ĝ = (2/A) z in MW (per degree for yaw), and the projected integrator
// (3.4), every step. Gains large enough that the estimates travel and reach the clip.
TEST(Esc, IntegratorFollowsTheSpecRecursionsFromTheMeasuredPower) {
  const std::size_t n = 3;
  EscConfig c;
  c.gain_ct = 2e-2;
  c.gain_yaw = 40.0;
  Esc esc(c);
  const auto setup = setup_for(n);
  const auto map = linear_map({0.8, -0.3, 0.5}, {0.01, -0.02, 0.005});
  const double a_h = (2.0 - c.hpf_rad_s) / (2.0 + c.hpf_rad_s);
  const double a_l = (2.0 - c.lpf_rad_s) / (2.0 + c.lpf_rad_s);
  const double ct_lo = 0.5 + c.amp_ct, ct_hi = 2.5 - c.amp_ct, yaw_lo = -30 + c.amp_yaw_deg, yaw_hi = 30 - c.amp_yaw_deg;
  std::vector<double> ct_hat(n, 2.0), yaw_hat_deg(n, 0.0), z_ct(n, 0.0), z_yaw(n, 0.0), xi_ct(n, 0.0), xi_yaw(n, 0.0);
  double eta = 0, p_prev = NAN;
  bool ct_clipped = false, yaw_clipped = false;
  double travelled_yaw = 0;
  model::TurbineCommands last_q = setup.initial_commands;
  run_on_map(esc, setup, 4000, map, [&](long k, const model::TurbineCommands& q, const Esc& e) {
    // P_{k−1}: what run_on_map measured, the map at q_{k−1} (q_{−1} = the initial commands).
    std::vector<double> pw(n);
    map(last_q, pw);
    double p_mw = 0;
    for (double x : pw) p_mw += x * 1e-6;
    if (k == 0) p_prev = p_mw;  // P_{−2} := P_{−1}
    eta = a_h * eta + 0.5 * (1.0 + a_h) * (p_mw - p_prev);
    p_prev = p_mw;
    for (std::size_t i = 0; i < n; ++i) {
      const double t_prev = static_cast<double>(k - 1);
      const double xc = k > 0 ? eta * std::sin(e.ct_frequencies()[i] * t_prev) : 0.0;
      const double xy = k > 0 ? eta * std::sin(e.yaw_frequencies()[i] * t_prev) : 0.0;
      z_ct[i] = a_l * z_ct[i] + 0.5 * (1.0 - a_l) * (xc + xi_ct[i]);
      z_yaw[i] = a_l * z_yaw[i] + 0.5 * (1.0 - a_l) * (xy + xi_yaw[i]);
      xi_ct[i] = xc;
      xi_yaw[i] = xy;
      const double g_ct = 2.0 / c.amp_ct * z_ct[i];             // MW per unit C'_T
      const double g_yaw = 2.0 / c.amp_yaw_deg * z_yaw[i];      // MW/deg
      const double ct_new = ct_hat[i] + c.gain_ct * g_ct;
      const double yaw_new = yaw_hat_deg[i] + c.gain_yaw * g_yaw;
      ct_clipped = ct_clipped || ct_new > ct_hi || ct_new < ct_lo;
      yaw_clipped = yaw_clipped || yaw_new > yaw_hi || yaw_new < yaw_lo;
      ct_hat[i] = std::clamp(ct_new, ct_lo, ct_hi);
      yaw_hat_deg[i] = std::clamp(yaw_new, yaw_lo, yaw_hi);
      travelled_yaw = std::max(travelled_yaw, std::abs(yaw_hat_deg[i]));
      ASSERT_NEAR(e.ct_estimate()[i], ct_hat[i], 1e-12) << "C'_T estimate " << i + 1 << ", call " << k;
      ASSERT_NEAR(e.yaw_estimate()[i] / kDeg, yaw_hat_deg[i], 1e-10) << "yaw estimate " << i + 1 << ", call " << k;
      ASSERT_NEAR(q.ct_prime[i], ct_hat[i] + c.amp_ct * std::sin(e.ct_frequencies()[i] * static_cast<double>(k)), 1e-12);
    }
    last_q = q;
  });
  EXPECT_TRUE(ct_clipped) << "the test needs an estimate that reaches the clip";
  EXPECT_GT(travelled_yaw, 1.0) << "the test needs yaw estimates that travel";
  EXPECT_TRUE(yaw_clipped) << "the test needs a yaw estimate that reaches the clip";
}

TEST(Esc, ConstantPowerLeavesEverythingAtTheInitialPointPlusDither) {
  Esc esc{EscConfig{}};
  const auto setup = setup_for(9);
  run_on_map(esc, setup, 500, [](const auto&, std::vector<double>& p) { std::fill(p.begin(), p.end(), 1.3e6); },
             [&](long k, const model::TurbineCommands& q, const Esc& e) {
               for (std::size_t i = 0; i < 9; ++i) {
                 ASSERT_EQ(e.ct_estimate()[i], 2.0);
                 ASSERT_EQ(e.yaw_estimate()[i], 0.0);
                 ASSERT_EQ(e.yaw_gradient()[i], 0.0);
                 const double t = static_cast<double>(k);
                 ASSERT_DOUBLE_EQ(q.ct_prime[i], 2.0 + 0.05 * std::sin(e.ct_frequencies()[i] * t));
                 ASSERT_DOUBLE_EQ(q.yaw[i], 2.0 * kDeg * std::sin(e.yaw_frequencies()[i] * t));
                 if (k == 0) {
                   ASSERT_EQ(q.yaw[i], 0.0);  // zero-phase sines: the first command is q_{-1}
                 }
               }
             });
}

// A map whose ascent leaves the box: estimates stop at bound ∓ A, every command stays inside the
// bounds, and the dithered command touches them. Also with gains so large that the loop is
// unstable. (ESC needs k s/(ω_h A) well below 1: the integrator's own ramp k s² passes the
// high-pass as an offset k s²/ω_h that must stay small against the dither response A s.)
void expect_commands_inside_bounds(double gain_ct, double gain_yaw, bool check_limits) {
  EscConfig c;
  c.gain_ct = gain_ct;
  c.gain_yaw = gain_yaw;
  Esc esc(c);
  auto setup = setup_for(4);
  setup.bounds = {1.8, 2.2, -6 * kDeg, 10 * kDeg};
  setup.initial_commands = model::TurbineCommands::uniform(4, 2.6, 0.0);  // outside: projected
  double ct_max = 0, ct_min = 9, yaw_max = -9, yaw_min = 9;
  long inside = 0;
  run_on_map(esc, setup, 20000, linear_map({0.2, -0.2, 0.2, -0.2}, {0.05, -0.05, -0.05, 0.05}),
             [&](long, const model::TurbineCommands& q, const Esc& e) {
               for (std::size_t i = 0; i < 4; ++i) {
                 inside += q.ct_prime[i] >= 1.8 && q.ct_prime[i] <= 2.2 && q.yaw[i] >= -6 * kDeg && q.yaw[i] <= 10 * kDeg;
                 ASSERT_GE(e.ct_estimate()[i], 1.8 + 0.05);
                 ASSERT_LE(e.ct_estimate()[i], 2.2 - 0.05);
                 ASSERT_GE(e.yaw_estimate()[i], -6 * kDeg + 2 * kDeg);
                 ASSERT_LE(e.yaw_estimate()[i], 10 * kDeg - 2 * kDeg);
                 ct_max = std::max(ct_max, q.ct_prime[i]), ct_min = std::min(ct_min, q.ct_prime[i]);
                 yaw_max = std::max(yaw_max, q.yaw[i]), yaw_min = std::min(yaw_min, q.yaw[i]);
               }
             });
  EXPECT_EQ(inside, 4 * 20000);
  if (!check_limits) return;
  EXPECT_NEAR(ct_max, 2.2, 1e-6);
  EXPECT_NEAR(ct_min, 1.8, 1e-6);
  EXPECT_NEAR(yaw_max, 10 * kDeg, 1e-6);
  EXPECT_NEAR(yaw_min, -6 * kDeg, 1e-6);
  // Ascent: positive slopes end at the top of the box, negative at the bottom.
  EXPECT_EQ(esc.ct_estimate()[0], 2.2 - 0.05);
  EXPECT_EQ(esc.ct_estimate()[1], 1.8 + 0.05);
  EXPECT_EQ(esc.yaw_estimate()[0], 10 * kDeg - 2 * kDeg);
  EXPECT_EQ(esc.yaw_estimate()[1], -6 * kDeg + 2 * kDeg);
}

TEST(Esc, ProjectionKeepsEveryCommandInsideTheBounds) {
  expect_commands_inside_bounds(1.5e-4, 0.024, true);
  expect_commands_inside_bounds(50, 5e4, false);
}

// A smooth non-linear map with an interior optimum, for the trajectory comparisons below.
void bowl(const model::TurbineCommands& q, std::vector<double>& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double yd = q.yaw[i] / kDeg - 4.0 + static_cast<double>(i);
    const double dc = q.ct_prime[i] - 1.7;
    p[i] = 1e6 * (2.0 - 0.004 * yd * yd - 0.6 * dc * dc + 0.001 * yd * dc);
  }
}

std::vector<model::TurbineCommands> trajectory(Esc& esc, std::size_t n, long steps) {
  std::vector<model::TurbineCommands> out;
  run_on_map(esc, setup_for(n), steps, bowl, [&](long, const model::TurbineCommands& q, const Esc&) { out.push_back(q); });
  return out;
}

// The controller's own yaw drive (issue 25): a rate limit below the dither's A ω caps every yaw
// step; off, the trajectory is the paper's command for command; a dead band wider than the dither
// holds the yaw at its start.
TEST(Esc, YawDriveLimitsTheRateAndTheDeadBandHoldsTheDither) {
  const std::size_t n = 3;
  Esc free_esc{EscConfig{}};
  const auto free_t = trajectory(free_esc, n, 2000);
  EscConfig off;
  off.yaw_actuator = {0.0, 0.0};
  Esc off_esc{off};
  const auto off_t = trajectory(off_esc, n, 2000);
  for (std::size_t k = 0; k < free_t.size(); ++k) EXPECT_EQ(free_t[k].yaw, off_t[k].yaw) << k;
  EscConfig lim;
  lim.yaw_actuator.rate_limit_deg_s = 0.02;
  Esc lim_esc{lim};
  const auto lim_t = trajectory(lim_esc, n, 2000);
  double max_free = 0, max_lim = 0;
  for (std::size_t k = 1; k < free_t.size(); ++k)
    for (std::size_t i = 0; i < n; ++i) {
      max_free = std::max(max_free, std::abs(free_t[k].yaw[i] - free_t[k - 1].yaw[i]));
      max_lim = std::max(max_lim, std::abs(lim_t[k].yaw[i] - lim_t[k - 1].yaw[i]));
    }
  EXPECT_GT(max_free, 0.025 * kDeg);  // the fastest dither: A ω = 2 deg x 0.008 rad/s on three turbines
  EXPECT_LE(max_lim, 0.02 * kDeg * (1 + 1e-12));
  EscConfig band;
  band.yaw_actuator.dead_band_deg = 5.0;
  Esc band_esc{band};
  const auto band_t = trajectory(band_esc, n, 500);
  for (const auto& q : band_t)
    for (double y : q.yaw) EXPECT_EQ(y, 0.0);
}

// controllers.md §0.2: configured in degrees = configured with the converted radian coefficients.
TEST(Esc, DegreeConfigEqualsRadianCoefficientsToRoundOff) {
  EscConfig c;
  c.amp_yaw_deg = 3.0;
  c.gain_yaw = 0.05;  // large enough that yaw moves by degrees over the run, stable
  c.gain_ct = 1e-3;
  Esc in_degrees(c);

  EscCoefficients k;
  k.amp_yaw = 3.0 * kPi / 180.0;
  k.amp_ct = 0.05;
  k.hpf_rad_s = 0.002;
  k.lpf_rad_s = 0.002;
  k.gain_yaw = 0.05 * (kPi / 180.0) * (kPi / 180.0);
  k.gain_ct = 1e-3;
  k.power_per_w = 1e-6;
  Esc in_radians(k);

  const auto a = trajectory(in_degrees, 3, 8000), b = trajectory(in_radians, 3, 8000);
  double moved = 0;
  for (std::size_t s = 0; s < a.size(); ++s)
    for (std::size_t i = 0; i < 3; ++i) {
      ASSERT_NEAR(a[s].yaw[i], b[s].yaw[i], 1e-13) << s;
      ASSERT_NEAR(a[s].ct_prime[i], b[s].ct_prime[i], 1e-13) << s;
      moved = std::max(moved, std::abs(in_degrees.yaw_estimate()[i]));
    }
  EXPECT_GT(moved, 1.0 * kDeg);  // the comparison is not of two frozen runs
  EXPECT_DOUBLE_EQ(in_radians.config().amp_yaw_deg, 3.0);
  EXPECT_DOUBLE_EQ(in_radians.config().gain_yaw, 0.05);
}

// The yaw gain is per degree: every step the estimate in degrees moves by k_γ ĝ_γ[MW/deg], both
// read from the signals (which are in config units).
TEST(Esc, YawGainIsPerDegreeInTheSignals) {
  EscConfig c;
  c.gain_yaw = 0.7;
  Esc esc(c);
  std::vector<double> sig(4 * 3), prev;
  long checked = 0;
  run_on_map(esc, setup_for(3), 3000, bowl, [&](long, const auto&, const Esc& e) {
    e.signals(sig);
    if (!prev.empty())
      for (std::size_t i = 0; i < 3; ++i) {
        const double step_deg = sig[3 + i] - prev[3 + i];
        ASSERT_NEAR(step_deg, 0.7 * sig[9 + i], 1e-12);
        const double step_ct = sig[i] - prev[i];
        ASSERT_NEAR(step_ct, 5e-4 * sig[6 + i], 1e-15);
        checked += sig[9 + i] != 0;
      }
    prev = sig;
  });
  EXPECT_GT(checked, 2000);
}

// Expected behaviour on a static concave map: ESC climbs to the optimum (yaw 4, 3 deg, C'_T 1.7)
// and stays there up to the dither-driven wobble. The frequencies are chosen apart from each
// other's second harmonics: with the spread set, 2ω_γ of a yaw channel lies within 0.001 rad/s
// of a C'_T channel, and the yaw curvature then biases that C'_T estimate by ~0.05 here.
TEST(Esc, FindsTheOptimumOfAStaticConcaveMap) {
  EscConfig c;
  c.gain_yaw = 0.05;
  c.frequency_set = FrequencySet::listed;
  c.freq_yaw_rad_s = {0.010, 0.014};
  c.freq_ct_rad_s = {0.040, 0.052};
  Esc esc(c);
  (void)trajectory(esc, 2, 40000);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(esc.yaw_estimate()[i] / kDeg, 4.0 - static_cast<double>(i), 0.1) << i;
    EXPECT_NEAR(esc.ct_estimate()[i], 1.7, 0.01) << i;
  }
}

// power_unit W with the gains scaled by 1e-6 (gain per W) is the same run as MW.
TEST(Esc, PowerUnitWattWithScaledGainsEqualsMegawatt) {
  EscConfig mw;
  mw.gain_yaw = 0.05;
  EscConfig w = mw;
  w.power_unit = control::PowerUnit::w;
  w.gain_yaw = 0.05e-6;
  w.gain_ct = mw.gain_ct * 1e-6;
  Esc a(mw), b(w);
  const auto ta = trajectory(a, 2, 8000), tb = trajectory(b, 2, 8000);
  for (std::size_t s = 0; s < ta.size(); ++s)
    for (std::size_t i = 0; i < 2; ++i) ASSERT_NEAR(ta[s].yaw[i], tb[s].yaw[i], 1e-12) << s;
  EXPECT_NEAR(a.yaw_gradient()[0] * 1e6, b.yaw_gradient()[0], 1e-6 * std::abs(b.yaw_gradient()[0]));
}

TEST(Esc, BackwardEulerFiltersAreAnOption) {
  Settings s("esc");
  s.set("filter_discretization", "backward_euler");
  s.set("gain_yaw", "0.05");
  auto be = control::make_controller("esc", s);
  EscConfig c;
  c.gain_yaw = 0.05;
  Esc tustin(c);
  auto& esc_be = dynamic_cast<Esc&>(*be);
  EXPECT_EQ(esc_be.config_json()["filter_discretization"], "backward_euler");
  const auto a = trajectory(tustin, 2, 8000), b = trajectory(esc_be, 2, 8000);
  double diff = 0;
  for (std::size_t s2 = 0; s2 < a.size(); ++s2) diff = std::max(diff, std::abs(a[s2].yaw[0] - b[s2].yaw[0]));
  // Different filters, same loop: the trajectories differ, by far less than they move.
  EXPECT_GT(diff, 0.0);
  EXPECT_LT(diff, 0.01 * std::abs(tustin.yaw_estimate()[0]));
}

// ---------------------------------------------------------------------------------------------
// Frequencies, signals, config

TEST(Esc, SpreadFrequenciesAreTheSpecTable) {
  Esc esc{EscConfig{}};
  esc.reset(setup_for(9));
  // Exactly the decimals of the table.
  EXPECT_EQ(esc.yaw_frequencies(),
            (std::vector<double>{0.006, 0.007, 0.008, 0.009, 0.010, 0.011, 0.012, 0.013, 0.014}));
  EXPECT_EQ(esc.ct_frequencies(),
            (std::vector<double>{0.0150, 0.0165, 0.0180, 0.0195, 0.0210, 0.0225, 0.0240, 0.0255, 0.0270}));
  const auto j = esc.config_json();
  EXPECT_EQ(j["frequency_set"], "spread");
  EXPECT_EQ(j["resolved_freq_yaw_rad_s"].size(), 9u);
  for (const char* key : {"amp_yaw_deg", "amp_ct", "freq_yaw_rad_s", "freq_ct_rad_s", "hpf_rad_s", "lpf_rad_s",
                          "gain_yaw", "gain_ct", "power_unit", "gradient_scaling", "filter_discretization"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["power_unit"], "MW");
  EXPECT_DOUBLE_EQ(j["gain_yaw"].get<double>(), 5e-3);
}

TEST(Esc, LiteralFrequenciesCollideAsTheSpecSays) {
  Settings s("esc");
  s.set("frequency_set", "literal");
  auto c = control::make_controller("esc", s);
  c->reset(setup_for(9));
  auto& esc = dynamic_cast<Esc&>(*c);
  EXPECT_EQ(esc.ct_frequencies(),
            (std::vector<double>{0.012, 0.014, 0.016, 0.018, 0.020, 0.022, 0.024, 0.026, 0.028}));
  EXPECT_EQ(esc.ct_frequencies()[0], esc.yaw_frequencies()[6]);  // 0.012
  EXPECT_EQ(esc.ct_frequencies()[1], esc.yaw_frequencies()[8]);  // 0.014
  // ... and every C'_T channel is the second harmonic of the same turbine's yaw channel.
  for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(esc.ct_frequencies()[i], 2 * esc.yaw_frequencies()[i]);
}

TEST(Esc, ExplicitFrequencyListsAreUsed) {
  Settings s("esc");
  s.set("freq_yaw_rad_s", "0.01, 0.02");
  s.set("freq_ct_rad_s", "[0.03, 0.04]");
  auto c = control::make_controller("esc", s);  // lists without frequency_set: explicit
  c->reset(setup_for(2));
  auto& esc = dynamic_cast<Esc&>(*c);
  EXPECT_EQ(esc.yaw_frequencies(), (std::vector<double>{0.01, 0.02}));
  EXPECT_EQ(esc.ct_frequencies(), (std::vector<double>{0.03, 0.04}));
  EXPECT_EQ(esc.config_json()["frequency_set"], "explicit");
}

// The shipped controller config states every default (controllers.md §7).
TEST(Esc, ShippedConfigFileIsTheDefaults) {
  auto settings = io::load_controller_settings(std::string(WFLAB_SOURCE_DIR) + "/cases/controllers/esc.yaml", "esc");
  auto from_file = control::make_controller("esc", settings);
  Esc defaults{EscConfig{}};
  EXPECT_EQ(from_file->config_json(), defaults.config_json());
  EXPECT_EQ(settings.values().size(), 12u);  // every key of EscConfig but the explicit lists
}

TEST(Esc, SignalNamesCarryUnits) {
  Esc esc{EscConfig{}};
  esc.reset(setup_for(2));
  const std::vector<std::string> expect = {"esc_CT_hat_1",       "esc_CT_hat_2",          "esc_yaw_hat_1_deg",
                                           "esc_yaw_hat_2_deg",  "esc_grad_CT_1_MW",      "esc_grad_CT_2_MW",
                                           "esc_grad_yaw_1_MW_per_deg", "esc_grad_yaw_2_MW_per_deg"};
  EXPECT_EQ(esc.signal_names(), expect);
  EXPECT_FALSE(esc.needs_flow_estimate());
  EXPECT_EQ(esc.name(), "esc");
}

#ifdef WFLAB_COUNT_ALLOCATIONS
TEST(Esc, StepDoesNotAllocate) {
  Esc esc{EscConfig{}};
  const auto setup = setup_for(9);
  esc.reset(setup);
  std::vector<double> p(9, 1e6);
  model::TurbineCommands q = setup.initial_commands;
  const long before = g_allocations.load();
  for (long k = 0; k < 1000; ++k) {
    p[k % 9] += 1e3 * std::sin(0.01 * static_cast<double>(k));
    const Measurements m{k, static_cast<double>(k), p, &q, nullptr};
    const auto& out = esc.step(m);
    p[0] += out.yaw[0];
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}
#endif

// ---------------------------------------------------------------------------------------------
// Errors: every message names the key and the value.

std::string config_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

std::string make_error(const std::vector<std::pair<std::string, std::string>>& kv) {
  Settings s("esc");
  for (const auto& [k, v] : kv) s.set(k, v);
  return config_error([&] { (void)control::make_controller("esc", s); });
}

TEST(EscConfigErrors, BadValuesNameKeyAndValue) {
  const struct {
    const char* key;
    const char* value;
    const char* allowed;
  } cases[] = {
      {"amp_yaw_deg", "-1", "> 0"},
      {"amp_yaw_deg", "0", "> 0"},
      {"amp_ct", "0", "> 0"},
      {"hpf_rad_s", "-0.002", "> 0"},
      {"lpf_rad_s", "0", "> 0"},
      {"gain_yaw", "-5e-3", ">= 0"},
      {"gain_ct", "-1", ">= 0"},
      {"gain_ct", "fast", "finite number"},
      {"frequency_set", "sprad", "did you mean 'spread'"},
      {"power_unit", "kW", "one of W, MW"},
      {"gradient_scaling", "one", "two_over_amplitude"},
      {"filter_discretization", "zoh", "tustin"},
      {"freq_yaw_rad_s", "0.01, x", "list"},
  };
  for (const auto& c : cases) {
    const std::string msg = make_error({{c.key, c.value}});
    EXPECT_NE(msg.find(std::string("esc.") + c.key), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.value), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.allowed), std::string::npos) << msg;
  }
}

TEST(EscConfigErrors, AllProblemsAreReportedTogether) {
  const std::string msg = make_error({{"amp_ct", "-2"}, {"gain_yw", "1"}, {"lpf_rad_s", "0"}});
  EXPECT_NE(msg.find("esc.amp_ct"), std::string::npos) << msg;
  EXPECT_NE(msg.find("esc.lpf_rad_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("esc.gain_yw"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'gain_yaw'"), std::string::npos) << msg;
}

TEST(EscConfigErrors, FrequencyListsMustFitTheSet) {
  std::string msg = make_error({{"frequency_set", "spread"}, {"freq_ct_rad_s", "0.02"}});
  EXPECT_NE(msg.find("esc.freq_ct_rad_s = 0.02"), std::string::npos) << msg;
  EXPECT_NE(msg.find("frequency_set = explicit"), std::string::npos) << msg;
  msg = make_error({{"frequency_set", "explicit"}, {"freq_yaw_rad_s", "0.01"}});
  EXPECT_NE(msg.find("esc.freq_ct_rad_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("required"), std::string::npos) << msg;
  msg = make_error({{"freq_yaw_rad_s", "0.01, 0.02"}, {"freq_ct_rad_s", "0.03"}});
  EXPECT_NE(msg.find("esc.freq_ct_rad_s = 0.03"), std::string::npos) << msg;
  EXPECT_NE(msg.find("as many entries as freq_yaw_rad_s (2)"), std::string::npos) << msg;
  msg = make_error({{"freq_yaw_rad_s", "0.01, -0.02"}, {"freq_ct_rad_s", "0.03, 0.04"}});
  EXPECT_NE(msg.find("esc.freq_yaw_rad_s = 0.01, -0.02"), std::string::npos) << msg;
  EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
}

TEST(EscConfigErrors, WrongTurbineCountIsRefusedAtReset) {
  Settings s("esc");
  s.set("freq_yaw_rad_s", "0.006, 0.007, 0.008");
  s.set("freq_ct_rad_s", "0.015, 0.0165, 0.018");
  auto c = control::make_controller("esc", s);
  const std::string msg = config_error([&] { c->reset(setup_for(9)); });
  EXPECT_NE(msg.find("esc.freq_yaw_rad_s = 0.006, 0.007, 0.008"), std::string::npos) << msg;
  EXPECT_NE(msg.find("esc.freq_ct_rad_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("9 values for this farm (got 3)"), std::string::npos) << msg;
  EXPECT_NO_THROW(c->reset(setup_for(3)));
}

TEST(EscConfigErrors, AmplitudeWithoutRoomInsideTheBoundsIsRefused) {
  EscConfig big;
  big.amp_yaw_deg = 30;
  big.amp_ct = 1.0;
  Esc esc(big);
  const std::string msg = config_error([&] { esc.reset(setup_for(9)); });
  EXPECT_NE(msg.find("esc.amp_yaw_deg = 30"), std::string::npos) << msg;
  EXPECT_NE(msg.find("esc.amp_ct = 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("half the yaw range (30 deg)"), std::string::npos) << msg;
  EscConfig fits;
  fits.amp_yaw_deg = 29.9;
  fits.amp_ct = 0.99;
  Esc ok(fits);
  EXPECT_NO_THROW(ok.reset(setup_for(9)));
}

TEST(EscConfigErrors, FrequencyAboveNyquistIsRefused) {
  EscConfig c;
  c.frequency_set = FrequencySet::listed;
  c.freq_yaw_rad_s = {0.01, 3.5};
  c.freq_ct_rad_s = {0.02, 0.03};
  Esc esc(c);
  const std::string msg = config_error([&] { esc.reset(setup_for(2)); });
  EXPECT_NE(msg.find("esc.freq_yaw_rad_s = 0.01, 3.5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Nyquist"), std::string::npos) << msg;
}

TEST(EscConfigErrors, TypedConfigIsValidatedToo) {
  EscConfig c;
  c.gain_yaw = -1;
  c.amp_ct = std::nan("");
  const std::string msg = config_error([&] { Esc esc(c); });
  EXPECT_NE(msg.find("esc.gain_yaw = -1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("esc.amp_ct = nan"), std::string::npos) << msg;
}

}  // namespace
