#include "wflab/core/number.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <system_error>

#include "wflab/core/error.hpp"

namespace wflab {

namespace {
constexpr std::string_view kBlanks = " \t\r\n";

// The text after an optional '+' (from_chars takes '-' but not '+'); "" if a sign follows it.
std::string_view without_plus(std::string_view t) {
  if (!t.starts_with('+')) return t;
  t.remove_prefix(1);
  return t.starts_with('+') || t.starts_with('-') ? std::string_view{} : t;
}
}  // namespace

std::string_view trim_blanks(std::string_view text) {
  const auto b = text.find_first_not_of(kBlanks);
  if (b == std::string_view::npos) return {};
  return text.substr(b, text.find_last_not_of(kBlanks) - b + 1);
}

std::optional<double> parse_double(std::string_view text) {
  const std::string_view t = without_plus(trim_blanks(text));
  if (t.empty()) return std::nullopt;
  double v = 0;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  return v;
}

std::optional<double> parse_finite(std::string_view text) {
  const auto v = parse_double(text);
  if (!v || !std::isfinite(*v)) return std::nullopt;
  return v;
}

std::optional<long> parse_integer(std::string_view text) {
  const std::string_view t = without_plus(trim_blanks(text));
  if (t.empty()) return std::nullopt;
  long v = 0;
  const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  return v;
}

double parse_finite_or_throw(std::string_view text, const std::string& key) {
  const auto v = parse_finite(text);
  if (!v) throw ConfigError(key, std::string(text), "a finite number");
  return *v;
}

double degrees_as_given(double rad) {
  const double deg = rad * (180.0 / std::numbers::pi);
  if (!std::isfinite(deg)) return deg;
  for (int digits = 1; digits <= 17; ++digits) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.*g", digits, deg);
    const double d = std::strtod(buf, nullptr);
    if (d * std::numbers::pi / 180.0 == rad || d * (std::numbers::pi / 180.0) == rad) return d;
  }
  return deg;
}

}  // namespace wflab
