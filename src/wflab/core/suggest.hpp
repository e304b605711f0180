#pragma once
/// @file "Did you mean" suggestions for misspelt names (config keys, enum values, CLI words).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace wflab {

/// Optimal-string-alignment distance between a and b: the number of single-character insertions,
/// deletions, substitutions and swaps of two adjacent characters turning a into b
/// ("lenght" -> "length" is 1). Case-sensitive.
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

/// The entry of `allowed` that `given` most likely meant, or "" if none is close.
///
/// Compared case-insensitively. A candidate is close if its edit distance is at most
/// max(2, |given|/3), or if one of the two is a prefix of the other ("dt" -> "dt_s",
/// "diameter" -> "diameter_m": unit suffixes are the common omission). The smallest distance
/// wins; ties go to the earlier entry of `allowed`.
[[nodiscard]] std::string closest_match(std::string_view given,
                                        const std::vector<std::string>& allowed);

/// "did you mean 'X'?" with X = closest_match(given, allowed), or "" if there is no close match.
[[nodiscard]] std::string did_you_mean(std::string_view given,
                                       const std::vector<std::string>& allowed);

/// The names separated by ", " ("klu, eigen_lu, gmres"), for "allowed: ..." messages.
[[nodiscard]] std::string join_names(const std::vector<std::string>& names);

}  // namespace wflab
