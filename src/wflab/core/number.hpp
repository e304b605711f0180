#pragma once
/// @file The one rule for numbers a user writes (STYLE §5): case and controller YAML scalars,
/// `--set key=value` overrides, `wflab bench --duration LABEL=SECONDS`, and the scalars of a sweep
/// file. Leading and trailing blanks (space, tab, CR, LF) are trimmed; then the whole rest must be
/// one decimal number (an optional single '+' or '-', digits, '.', an exponent; no hex, no
/// thousands separators, nothing after it) within a double's range (not 1e400, not 1e-400,
/// which would silently be 0); a number for a key must also be finite (no inf, nan).
#include <optional>
#include <string>
#include <string_view>

namespace wflab {

/// `text` without leading and trailing blanks (space, tab, CR, LF).
[[nodiscard]] std::string_view trim_blanks(std::string_view text);

/// The number `text` is by the rule above, finite or not ("nan", "inf" and "-inf" read as such:
/// what wflab writes into CSV files for non-finite values); nullopt if it is not one number.
[[nodiscard]] std::optional<double> parse_double(std::string_view text);

/// The finite number `text` is by the rule above; nullopt if it is not one, or is not finite.
[[nodiscard]] std::optional<double> parse_finite(std::string_view text);

/// The integer `text` is by the rule above (an optional sign and digits only; no "1.0", no "1e3");
/// nullopt if it is not one or does not fit a long.
[[nodiscard]] std::optional<long> parse_integer(std::string_view text);

/// parse_finite() for the value of `key`.
/// @throws ConfigError naming key, the value as written, and "a finite number" unless it is one.
[[nodiscard]] double parse_finite_or_throw(std::string_view text, const std::string& key);

/// An angle in radians back in degrees as the user wrote it: the decimal with the fewest
/// significant digits whose conversion to radians (deg · π/180, either order of the operations)
/// gives `rad` exactly, so a bound given as -30 deg reads -30 and not -29.999999999999996; the
/// plain product rad · 180/π when no shorter decimal does (an angle computed, not given).
[[nodiscard]] double degrees_as_given(double rad);

}  // namespace wflab
