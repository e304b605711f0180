#pragma once
/// @file Atomic output files (STYLE §6): write to a temporary file in the target's folder, flush,
/// fsync, then rename over the target. A crash or an error never leaves a complete-looking half
/// file under the target name: readers see either the old content or the new one.
///
/// The temporary file is named `.<name>.tmp.<pid>.<k>` (k = 0, 1, ... the first name that does
/// not exist yet, created with O_EXCL), so concurrent writers never share a temporary file and
/// stale ones left by a killed process are skipped rather than reused.
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <string_view>

namespace wflab {

/// What an atomic write survives. Both leave, under the target name, the old content or the new
/// one and never a half file if the process is killed at any moment (the rename is atomic).
/// `power_loss` also fsyncs the file before the rename and its folder after it, so that a crash
/// of the machine does not lose or truncate it; `process_kill` skips the two fsyncs (each can take
/// milliseconds): for a file rewritten often while a program runs (a sweep's results so far),
/// whose last version is written with `power_loss`.
enum class Durability { power_loss, process_kill };

/// Writes `contents` to `path` atomically: temporary file in the same folder, write, fsync
/// (unless `durability` is process_kill), rename over `path` (replacing an existing file). The
/// new file gets mode 0666 minus the umask.
///
/// @throws IoError (the path, the step that failed and the
///         OS error, e.g. "No such file or directory") if the folder is missing or not writable,
///         the disk is full, or `path` is an existing folder. The temporary file is removed.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents,
                           Durability durability = Durability::power_loss);

/// Streaming variant of write_file_atomically() for files too large to build in memory:
///
///     AtomicFileWriter w(path);   // creates the temporary file
///     w.stream() << ...;          // write
///     w.commit();                 // flush, fsync, rename over path
///
/// Destroying the writer without a successful commit() removes the temporary file and leaves
/// `path` untouched (absent, or with its old content). Not thread-safe; movable, not copyable.
class AtomicFileWriter {
 public:
  /// Creates the temporary file next to `path`.
  /// @throws IoError if the temporary file cannot be
  ///         created (missing or unwritable folder, `path` without a file name, ...).
  explicit AtomicFileWriter(const std::filesystem::path& path);
  /// Removes the temporary file unless commit() succeeded. Never throws.
  ~AtomicFileWriter();
  AtomicFileWriter(AtomicFileWriter&&) noexcept;
  AtomicFileWriter& operator=(AtomicFileWriter&&) noexcept;
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// The stream writing into the temporary file (binary: no newline translation). Write errors
  /// set the stream's badbit and are reported by commit().
  /// @pre the writer is open (not moved from, commit() not called yet).
  [[nodiscard]] std::ostream& stream();

  /// Flushes, fsyncs (unless `durability` is process_kill) and closes the temporary file, then
  /// renames it over the target (and fsyncs its folder, unless process_kill).
  /// Afterwards the writer is closed whether or not this succeeded.
  /// @pre the writer is open (commit() may be called only once).
  /// @throws IoError (the target path, the failed step and
  ///         the OS error) if any write, the fsync or the rename failed; the temporary file is
  ///         removed and the target is left untouched.
  void commit(Durability durability = Durability::power_loss);

  /// The target path given to the constructor.
  [[nodiscard]] const std::filesystem::path& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wflab
