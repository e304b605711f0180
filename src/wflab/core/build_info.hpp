#pragma once
/// @file What build made this binary: recorded in every run summary.
#include <string>

namespace wflab {

struct BuildInfo {
  std::string git_commit;  ///< short hash, "-dirty" if the tree had uncommitted changes
  std::string build_type;  ///< CMAKE_BUILD_TYPE
  std::string compiler;
  std::string version;     ///< wflab's version
};

[[nodiscard]] BuildInfo build_info();

/// CPU model and number of logical cores of this machine (from /proc/cpuinfo where available).
[[nodiscard]] std::string cpu_model();
[[nodiscard]] unsigned logical_cores();

}  // namespace wflab
