#pragma once
// Test support: the printed numbers of spec/wfsim-model.md §7.2 (Octave run of the official
// MATLAB WFSim: greedy from uniform flow, the paper case). Relative tolerance 1e-5: the table
// prints six significant digits per turbine, half a unit of the sixth digit is at most 5e-6
// relative, and 1e-5 leaves a factor two for round-off (measured: at most 4.0e-6, at k = 100).
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "wflab/model/turbine_commands.hpp"

namespace wflab::test_support {
struct Row {
  double total;
  std::vector<double> p;
};
inline const std::map<long, Row>& spec_table() {
  static const std::map<long, Row> t = {
      {1, {6.869307e7, {7.63256e6, 7.63256e6, 7.63256e6, 7.63256e6, 7.63256e6, 7.63256e6, 7.63256e6, 7.63256e6, 7.63256e6}}},
      {2, {6.781640e7, {7.53492e6, 7.54039e6, 7.53492e6, 7.53229e6, 7.53652e6, 7.53229e6, 7.53345e6, 7.53818e6, 7.53345e6}}},
      {5, {4.766403e7, {5.29298e6, 5.40354e6, 5.29298e6, 5.23812e6, 5.32087e6, 5.23794e6, 5.26120e6, 5.35539e6, 5.26100e6}}},
      {10, {3.203325e7, {3.56024e6, 3.71953e6, 3.56026e6, 3.47671e6, 3.58606e6, 3.47581e6, 3.50832e6, 3.63905e6, 3.50727e6}}},
      {50, {1.781487e7, {2.13837e6, 2.34249e6, 2.13844e6, 1.82375e6, 1.88997e6, 1.82451e6, 1.84909e6, 1.95794e6, 1.85031e6}}},
      {100, {1.325905e7, {2.09044e6, 2.22483e6, 2.09059e6, 1.13327e6, 1.08889e6, 1.13330e6, 1.16657e6, 1.15748e6, 1.17370e6}}},
      {1000, {7.693736e6, {2.10106e6, 2.24387e6, 2.10115e6, 3.08875e5, 1.26162e5, 3.09032e5, 2.10725e5, 7.67792e4, 2.16083e5}}},
      {2000, {7.685420e6, {2.10101e6, 2.24378e6, 2.10110e6, 3.08443e5, 1.25931e5, 3.08622e5, 2.07264e5, 7.67737e4, 2.12495e5}}},
      {4000, {7.685320e6, {2.10101e6, 2.24378e6, 2.10110e6, 3.08437e5, 1.25929e5, 3.08618e5, 2.07216e5, 7.67755e4, 2.12456e5}}},
      {6000, {7.685320e6, {2.10101e6, 2.24378e6, 2.10110e6, 3.08437e5, 1.25929e5, 3.08618e5, 2.07216e5, 7.67755e4, 2.12456e5}}},
  };
  return t;
}
inline constexpr double kTableRelTol = 1e-5;
/// For the numbers of spec §7.3 (test_paper_spin_up.cpp; not re-measured by issue 16).
inline constexpr double kRelTol = 2e-5;

inline void expect_row(long k, const model::TurbineOutputs& out) {
  const Row& row = spec_table().at(k);
  EXPECT_NEAR(out.total_power(), row.total, kTableRelTol * row.total) << "total, k = " << k;
  for (std::size_t t = 0; t < 9; ++t)
    EXPECT_NEAR(out.power[t], row.p[t], kTableRelTol * row.p[t]) << "T" << t + 1 << ", k = " << k;
}
}  // namespace wflab::test_support

