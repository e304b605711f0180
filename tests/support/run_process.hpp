#pragma once
/// Test support: run a shell command, collect stdout + stderr and the exit code.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace wflab::test_support {

struct ProcessResult {
  int code;            ///< exit code, -1 if the command did not exit normally
  std::string output;  ///< stdout + stderr
};

inline ProcessResult run_process(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// The wflab CLI of this build with `args`.
inline ProcessResult run_cli(const std::string& args) { return run_process(std::string(WFLAB_CLI) + " " + args); }

}  // namespace wflab::test_support
