#include "wflab/core/build_info.hpp"

#include <fstream>
#include <thread>

namespace wflab {

namespace detail {
extern const char* const kGitCommit;
}

BuildInfo build_info() {
  return {detail::kGitCommit, WFLAB_BUILD_TYPE, WFLAB_COMPILER, "0.1.0"};
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  return "unknown";
}

unsigned logical_cores() { return std::thread::hardware_concurrency(); }

}  // namespace wflab
