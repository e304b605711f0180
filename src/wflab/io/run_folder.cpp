#include "wflab/io/run_folder.hpp"

#include <system_error>

#include "wflab/core/error.hpp"

namespace wflab::io {

namespace fs = std::filesystem;

const std::vector<std::string>& run_folder_entries() {
  static const std::vector<std::string> e = {kRunCompleteMark,
                                             "timeseries.csv",
                                             "fields.csv",
                                             "snapshots",
                                             "estimate_snapshots",
                                             "failed_run_steps_before_failure.csv",
                                             "failed_run_snapshots_before_failure"};
  return e;
}

void begin_run_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw IoError(dir.string(), "the output folder cannot be created (" + (ec ? ec.message() : std::string("not a folder")) + ")");
  for (const auto& name : run_folder_entries()) {  // the mark first: from here on the folder is incomplete
    fs::remove_all(dir / name, ec);
    if (ec) throw IoError((dir / name).string(), "an earlier run's file cannot be removed (" + ec.message() + ")");
  }
}

bool run_folder_complete(const fs::path& dir) {
  return fs::is_regular_file(dir / kRunCompleteMark) && fs::is_regular_file(dir / "timeseries.csv");
}

void require_complete_run_folder(const fs::path& dir, const std::string& key) {
  if (run_folder_complete(dir)) return;
  const bool has_mark = fs::is_regular_file(dir / kRunCompleteMark);
  throw ConfigError(key, dir.string(),
                    std::string("a complete run folder (") + (has_mark ? "timeseries.csv is missing" : "no summary.json") +
                        ": its run was stopped, failed or is still going; summary.json is written last)");
}

}  // namespace wflab::io
