#pragma once
/// @file Flow-field snapshots taken during a run (`wflab run --snapshot-every N`), for pictures and
/// movies of the flow.
///
/// Layout of the finished folder (e.g. DIR/snapshots/):
///
///     index.csv                 step,t_s,file,CT_1..CT_N,yaw_1_deg..yaw_N_deg
///     fields_<step>.csv         i,j,x_m,y_m,u_ms,v_ms (io::write_fields_csv), one per index row
///
/// `step` counts the run's steps (0 = the initial state of the run, K = its last step), t_s is the
/// simulated time of the field, and CT/yaw are the commands applied over the step that ended at
/// that field (for step 0: the initial commands of the run). <step> is zero-padded to the width of
/// K (at least 6 digits), so the files sort in time order.
///
/// Snapshots are written while the run goes on, into a hidden temporary folder next to the target
/// (`.<name>.tmp.<pid>`). Only commit() puts them under the target name, after the run completed:
/// a failed run (exception) leaves no snapshot folder (STYLE §6, like every other result file).
#include <cstddef>
#include <filesystem>
#include <string>

namespace wflab::model {
class Grid;
struct FlowState;
struct TurbineCommands;
}  // namespace wflab::model

namespace wflab::io {

/// Writes every N-th step's u, v field (plus steps 0 and K) with its time and turbine commands.
class SnapshotWriter {
 public:
  /// Creates the temporary folder next to `target`.
  /// @param target the final folder (replaced by commit() if it exists)
  /// @param grid the plant's grid (must outlive the writer)
  /// @param every N: a snapshot at every step k with k % N == 0, and at k = total_steps
  /// @param total_steps K, the run's number of steps
  /// @pre n_turbines > 0, every > 0, total_steps >= 0 (checked, abort otherwise).
  /// @throws IoError if the temporary folder cannot be created.
  SnapshotWriter(std::filesystem::path target, const model::Grid& grid, std::size_t n_turbines, long every,
                 long total_steps);
  /// Removes the temporary folder unless commit() succeeded. Never throws.
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  /// Writes the snapshot of run step `step` if it is one of the snapshot steps; otherwise nothing.
  /// @pre commit() not called yet; applied has N entries (checked, abort otherwise).
  /// @throws IoError if the field file cannot be written.
  void observe(long step, const model::FlowState& state, const model::TurbineCommands& applied);

  /// Writes index.csv and moves the temporary folder to the target (an old target folder is
  /// removed first). Call once, after the run completed.
  /// @throws IoError if the folder cannot be moved.
  void commit();
  /// The same under another name (a failed run keeps its snapshots as
  /// `failed_run_snapshots_before_failure/`, never under the name of a complete run's).
  void commit(const std::filesystem::path& target);

  /// Number of snapshots written so far.
  [[nodiscard]] std::size_t size() const noexcept { return count_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  const model::Grid& grid_;
  std::size_t n_turbines_;
  long every_;
  long total_steps_;
  int width_;
  std::size_t count_ = 0;
  std::string index_;  // index.csv being built, header included
  bool committed_ = false;
};

}  // namespace wflab::io
