#pragma once
/// Test support: one column of a run's timeseries by name (a failure if it is missing).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "wflab/io/output.hpp"

namespace wflab::test_support {

inline std::vector<double> column(const io::TimeseriesRecorder& ts, const std::string& name) {
  const auto names = ts.column_names();
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  std::vector<double> v;
  if (it == names.end()) return v;
  const auto c = static_cast<std::size_t>(it - names.begin());
  for (std::size_t k = 0; k < ts.n_rows(); ++k) v.push_back(ts.row(k)[c]);
  return v;
}

}  // namespace wflab::test_support
