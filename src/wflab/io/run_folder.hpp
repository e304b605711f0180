#pragma once
/// @file A run's output folder as one unit (issue 26.7): summary.json is its completion mark,
/// removed before anything else when a run starts in the folder and written last when it ends,
/// so a folder whose run was killed, failed or is still going never looks complete, also when
/// an earlier run's files were in it. Readers (the sweep's resume, `wflab plot`, Python's
/// records.read_run_folder) ask run_folder_complete() first.
#include <filesystem>
#include <string>
#include <vector>

namespace wflab::io {

/// The completion mark of a run folder (written last by harness::run_case).
inline constexpr const char* kRunCompleteMark = "summary.json";

/// The files and folders a run writes into its folder, the completion mark first.
[[nodiscard]] const std::vector<std::string>& run_folder_entries();

/// Prepares `dir` for a new run: creates it, then removes an earlier run's completion mark and
/// then its other files (run_folder_entries()); files that are not a run's are kept.
/// @throws IoError if the folder cannot be created or an old file cannot be removed.
void begin_run_folder(const std::filesystem::path& dir);

/// True if `dir` holds a complete run: its completion mark and timeseries.csv.
[[nodiscard]] bool run_folder_complete(const std::filesystem::path& dir);

/// @throws ConfigError naming `key`, the folder and what it lacks unless run_folder_complete(dir).
void require_complete_run_folder(const std::filesystem::path& dir, const std::string& key);

}  // namespace wflab::io
