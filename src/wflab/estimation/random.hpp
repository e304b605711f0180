#pragma once
/// @file Seeded randomness as a pure function of (seed, member, step, purpose) (STYLE §12b): every
/// stream is keyed by those four numbers alone, so an ensemble's draws do not depend on the number
/// of threads or the order in which members are stepped. The generator is SplitMix64 (Steele,
/// Lea, Flood 2014) keyed by a hash of the four numbers; normals by the Box–Muller transform. Both
/// are written out here (a few lines), so a seed gives the same numbers with any standard library.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace wflab::estimation {

/// What a stream is drawn for; part of its key, so two purposes never share numbers.
enum class Purpose : std::uint64_t {
  initial_state = 1,   ///< a member's initial perturbation of u, v
  initial_inflow = 2,  ///< a member's initial inflow (speed, direction)
  process_noise = 3,   ///< the forecast's additive noise on u, v
  inflow_walk = 4,     ///< the random walk of a member's inflow
  observation = 5,     ///< the perturbed observations of the stochastic EnKF
  measurement = 6,     ///< the sensors' noise on the plant's values (the harness's measurements)
};

/// Standard normal numbers from the stream keyed by (seed, member, step, purpose).
class NormalStream {
 public:
  NormalStream(std::uint64_t seed, std::uint64_t member, std::uint64_t step, Purpose purpose) noexcept
      : state_(mix(mix(mix(mix(seed) ^ member) ^ step) ^ static_cast<std::uint64_t>(purpose))) {}

  /// The next N(0, 1) number.
  double next() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = uniform(), u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  /// The next number uniform on the open interval (0, 1).
  double uniform() noexcept { return (static_cast<double>(next_u64() >> 11) + 0.5) * 0x1.0p-53; }

 private:
  static constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  static std::uint64_t finalize(std::uint64_t z) noexcept {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  static std::uint64_t mix(std::uint64_t x) noexcept { return finalize(x + kGolden); }
  std::uint64_t next_u64() noexcept { return finalize(state_ += kGolden); }

  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// Standard normal numbers by the ziggurat method (G. Marsaglia, W. W. Tsang, "The Ziggurat
/// Method for Generating Random Variables", J. Stat. Softw. 5(8), 2000; 256 layers, Marsaglia's
/// 1964 tail), from the SplitMix64 stream of the same key as NormalStream (another sequence of
/// numbers). About 99 % of the draws cost one 64-bit number, a table look-up and a product, no
/// logarithm or sine: for the EnKF's process noise (one number per velocity unknown per member
/// and step), where Box–Muller's log and sincos were a measured 4 % of an EnKF step.
class ZigguratStream {
 public:
  ZigguratStream(std::uint64_t seed, std::uint64_t member, std::uint64_t step, Purpose purpose) noexcept
      : bits_(seed, member, step, purpose) {}

  /// The next N(0, 1) number.
  double next() noexcept {
    const Table& t = table();
    for (;;) {
      const std::uint64_t b = bits_.next_bits();
      const unsigned i = static_cast<unsigned>(b & 255U);
      const double sign = (b & 256U) ? -1.0 : 1.0;
      const double z = static_cast<double>(b >> 11) * 0x1.0p-53 * t.x[i];
      if (z < t.x[i + 1]) return sign * z;  // inside the layer's rectangle under the curve
      if (i == 0) {                          // the tail beyond r (Marsaglia 1964)
        double a, c;
        do {
          a = -std::log(bits_.uniform()) / kR;
          c = -std::log(bits_.uniform());
        } while (c + c < a * a);
        return sign * (kR + a);
      }
      // The wedge between the layer's inner rectangle and the curve.
      if (t.f[i] + bits_.uniform() * (t.f[i + 1] - t.f[i]) < std::exp(-0.5 * z * z)) return sign * z;
    }
  }

 private:
  static constexpr double kR = 3.6541528853610088;   // the base layer's right edge (256 layers)
  static constexpr double kV = 4.92867323399e-3;     // every layer's area
  struct Table {
    std::array<double, 257> x{};  // x[0] = V / f(r) (the base's width), x[1] = r, ..., x[256] = 0
    std::array<double, 257> f{};  // f(x[i]) = exp(-x[i]²/2)
  };
  static const Table& table() noexcept {
    static const Table t = [] {
      Table r;
      const auto f = [](double x) { return std::exp(-0.5 * x * x); };
      r.x[0] = kV / f(kR);
      r.x[1] = kR;
      for (int i = 1; i < 255; ++i) r.x[i + 1] = std::sqrt(-2.0 * std::log(f(r.x[i]) + kV / r.x[i]));
      r.x[256] = 0.0;
      for (int i = 0; i <= 256; ++i) r.f[i] = f(r.x[i]);
      r.f[0] = f(kR);  // the base layer's top (its x[0] is a width, not a point of the curve)
      return r;
    }();
    return t;
  }
  class Bits {  // SplitMix64 keyed as NormalStream's
   public:
    Bits(std::uint64_t seed, std::uint64_t member, std::uint64_t step, Purpose purpose) noexcept
        : state_(mix(mix(mix(mix(seed) ^ member) ^ step) ^ static_cast<std::uint64_t>(purpose))) {}
    std::uint64_t next_bits() noexcept { return finalize(state_ += kGolden); }
    double uniform() noexcept { return (static_cast<double>(next_bits() >> 11) + 0.5) * 0x1.0p-53; }

   private:
    static constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
    static std::uint64_t finalize(std::uint64_t z) noexcept {
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
      return z ^ (z >> 31);
    }
    static std::uint64_t mix(std::uint64_t x) noexcept { return finalize(x + kGolden); }
    std::uint64_t state_;
  };
  Bits bits_;
};

}  // namespace wflab::estimation
