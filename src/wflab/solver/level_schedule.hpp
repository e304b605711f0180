#pragma once
/// @file The level schedule of a triangular solve (or of an incomplete factorization): rows of
/// one level depend only on rows of lower levels, so visiting the rows level by level gives the
/// core many independent dependency chains at once instead of one, with the arithmetic of every
/// row, and so the result, that of the plain row order. Used by Ilu0 and CholmodFactor.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace wflab::solver {

/// The rows 0 .. level.size() - 1 ordered by their level (level[r] >= 0), in increasing row order
/// within a level: a counting sort.
[[nodiscard]] inline std::vector<int> rows_by_level(const std::vector<int>& level) {
  int depth = 0;
  for (int l : level) depth = std::max(depth, l + 1);
  std::vector<int> start(static_cast<std::size_t>(depth) + 1, 0);
  for (int l : level) ++start[static_cast<std::size_t>(l) + 1];
  for (int l = 0; l < depth; ++l) start[static_cast<std::size_t>(l) + 1] += start[static_cast<std::size_t>(l)];
  std::vector<int> order(level.size());
  for (std::size_t r = 0; r < level.size(); ++r)
    order[static_cast<std::size_t>(start[static_cast<std::size_t>(level[r])]++)] = static_cast<int>(r);
  return order;
}

}  // namespace wflab::solver
