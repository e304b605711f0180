#pragma once
/// @file Covariance localisation (estimation.md §3): the compactly supported correlation function
/// of Gaspari & Cohn (1999), eq. (4.10).
namespace wflab::estimation {

/// ρ(d) of [GC1999] eq. (4.10) with z = d / c: 1 at d = 0, 0 from d = 2c on, twice continuously
/// differentiable. `length_m` is c, WFObs's `l_locl` (WFObs_o_enkf_localization.m uses d/l_locl
/// with the support 2 l_locl); so wflab's `localization_m` is c and the support is 2c.
/// length_m <= 0 means no localisation (ρ = 1 everywhere).
[[nodiscard]] double gaspari_cohn(double distance_m, double length_m) noexcept;

}  // namespace wflab::estimation
