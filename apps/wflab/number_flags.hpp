#pragma once
/// @file The number rule of core/number.hpp for the CLI's numeric flags (`run --duration`,
/// `bench --spinup`, `optimize --starts`, ...): CLI11 validators that check a flag's text before
/// CLI11 converts it, so `--duration 10s`, `--duration 1e-400` (which the conversion read as 0)
/// and `--starts 2.5` are refused naming the flag, the value and what is allowed (exit 2), and
/// `--seed -3` is not wrapped around into an unsigned seed.
#include <CLI/CLI.hpp>
#include <limits>
#include <string>

#include "wflab/core/number.hpp"

namespace wflab::cli {

// The validators have no description: --help shows the option's type alone ("FLOAT", not
// "FLOAT:NUMBER"); their messages say what is allowed.

/// A finite decimal number within a double's range.
inline CLI::Validator finite_number() {
  return {[](std::string& text) -> std::string {
            if (parse_finite(text)) return {};
            return "'" + text + "' is not a finite number (digits, '.', an exponent; within a double's range)";
          },
          ""};
}

/// A whole number (an optional sign and digits, within a long's range) of at least `min`.
inline CLI::Validator whole_number(long min = std::numeric_limits<long>::min()) {
  return {[min](std::string& text) -> std::string {
            const auto v = parse_integer(text);
            if (v && *v >= min) return {};
            std::string allowed = "a whole number (an optional sign and digits)";
            if (min != std::numeric_limits<long>::min()) allowed = "a whole number of at least " + std::to_string(min);
            return "'" + text + "' is not " + allowed;
          },
          ""};
}

}  // namespace wflab::cli
