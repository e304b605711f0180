#pragma once
/// @file Seeded randomness as a pure function of (seed, member, step, purpose) (STYLE §12b): every
/// stream is keyed by those four numbers alone, so an ensemble's draws do not depend on the number
/// of threads or the order in which members are stepped. The generator is SplitMix64 (Steele,
/// Lea, Flood 2014) keyed by a hash of the four numbers; normals by the Box–Muller transform. Both
/// are written out here (a few lines), so a seed gives the same numbers with any standard library.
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

}  // namespace wflab::estimation
