#include "wflab/core/suggest.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

namespace wflab {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Three rolling rows: the transposition case looks two rows back.
  const std::size_t m = b.size();
  std::vector<std::size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
  for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        cur[j] = std::min(cur[j], prev2[j - 2] + 1);
      }
    }
    std::swap(prev2, prev);
    std::swap(prev, cur);
  }
  return prev[m];
}

namespace {
std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
}  // namespace

std::string closest_match(std::string_view given, const std::vector<std::string>& allowed) {
  if (given.empty()) return {};
  const std::string g = lower(given);
  const std::size_t threshold = std::max<std::size_t>(2, g.size() / 3);
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  const std::string* best = nullptr;
  for (const auto& candidate : allowed) {
    const std::string c = lower(candidate);
    const std::size_t d = edit_distance(g, c);
    const bool prefix = c.starts_with(g) || g.starts_with(c);
    if ((d <= threshold || prefix) && d < best_d) {
      best_d = d;
      best = &candidate;
    }
  }
  return best != nullptr ? *best : std::string{};
}

std::string did_you_mean(std::string_view given, const std::vector<std::string>& allowed) {
  const std::string match = closest_match(given, allowed);
  return match.empty() ? std::string{} : "did you mean '" + match + "'?";
}

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace wflab
