#pragma once
// The CLI's subcommands. Each returns the process exit code; errors are thrown as
// ConfigError (exit 2) or NumericalError (exit 3) and mapped in main.cpp.
#include <optional>
#include <string>
#include <vector>

#include "wflab/io/case_config.hpp"

namespace wflab::cli {

struct RunOptions {
  std::string case_file;
  double duration_s = 0;
  std::string out_dir;
  std::optional<std::string> ct;        // "--ct" text
  std::optional<std::string> yaw_deg;   // "--yaw" text
  std::optional<std::string> inputs;    // "--inputs" CSV
  std::optional<std::string> save_state;
  std::optional<std::string> load_state;
  std::optional<std::string> linear_solver;  // override of solver.linear_solver
  std::optional<std::string> controller;
  std::optional<std::string> controller_config;
  std::vector<std::string> set;             // --set key=value
  std::string estimator = "perfect";
  long snapshot_every = 0;                  // --snapshot-every N: u, v every N steps (0 = none)
  bool quiet = false;
};

int run_command(const RunOptions& options);
/// load_case_file, with the file's path in front of every validation issue's key.
/// @throws ConfigError
[[nodiscard]] io::CaseConfig load_case(const std::string& case_file);
int check_config_command(const std::string& case_file);

}  // namespace wflab::cli
