#pragma once
/// @file Binary checkpoints of the plant state, so a run can stop and continue bit-identically.
///
/// A checkpoint holds the full state of spec/wfsim-model.md §5.4: the ghost-updated fields u, v,
/// p *and* the solution vector X* of the last solve (the ghost update overwrites p unknowns, so X
/// cannot be rebuilt from the fields), plus time and step count.
///
/// Since version 2 it also holds the solutions of the two steps before, x_prev and x_prev2, as far
/// as the state knows them (the next step's initial guess extrapolates from them,
/// model::WindFarmModel::step), so a resumed run stays bit-identical to an uninterrupted one.
/// Version 1 files still load (no earlier solutions: the first steps after them start from a
/// lower-order guess, converged solves that can differ from the uninterrupted run's in the last
/// bits).
///
/// Format (version 2), all integers and doubles little-endian, doubles as their IEEE-754 bits:
///
/// | offset | size | content |
/// |---|---|---|
/// | 0 | 8 | magic "WFLABCKP" |
/// | 8 | 4 | format version, uint32 (= 2; 1 is read too) |
/// | 12 | 4 | nx, uint32 |
/// | 16 | 4 | ny, uint32 |
/// | 20 | 4 | n = length of x, uint32 |
/// | 24 | 8 | time_s, double |
/// | 32 | 8 | step, int64 |
/// | 40 | 8 | case fingerprint, uint64 |
/// | 48 | 8·nx·ny each | u, v, p (field order of model::Grid::field) |
/// | … | 8·n | x |
/// | … | 8 | m = number of earlier solutions, uint64 (0, 1 or 2; absent in version 1) |
/// | … | 8·n·m | x_prev if m >= 1, then x_prev2 if m = 2 (absent in version 1) |
/// | end−8 | 8 | FNV-1a 64 checksum of every byte before it, uint64 |
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "wflab/model/flow_state.hpp"

namespace wflab::io {

/// Version written by save_checkpoint(); load_checkpoint() reads it and version 1.
inline constexpr std::uint32_t kCheckpointFormatVersion = 2;

/// FNV-1a 64-bit hash of `bytes`, the hash that also checksums checkpoint files. Callers use it
/// to fingerprint a canonical text of the case (physics parameters, grid, turbine layout), so a
/// checkpoint is never loaded into a different case. Not cryptographic: it detects accidents
/// (any single changed byte is always detected), not tampering. Never throws.
[[nodiscard]] std::uint64_t fingerprint_bytes(std::string_view bytes) noexcept;

/// Writes `state` and `case_fingerprint` to `path` in the format above, atomically
/// (core/atomic_file.hpp): an interrupted save never leaves a loadable-looking partial file.
/// time_s, step and every field value are stored bit-exactly.
///
/// @pre state.nx, state.ny > 0 and u, v, p each hold nx*ny values (checked, abort otherwise).
/// @throws NumericalError if the state holds a NaN or Inf (such a file could not be loaded).
/// @throws IoError if the file cannot be written.
void save_checkpoint(const std::filesystem::path& path, const model::FlowState& state,
                     std::uint64_t case_fingerprint);

/// Reads a checkpoint written by save_checkpoint() and checks it belongs to the current case.
/// The returned state is bit-identical to the saved one.
///
/// @param expected_nx, expected_ny  grid of the current case
/// @param expected_n  length of X of the current case (model::Grid::n())
/// @param expected_fingerprint  fingerprint_bytes() of the current case's canonical text
/// @param key  the config key or CLI flag that named the file, used as ConfigError key
/// @throws ConfigError (key = `key`, value = `path`, allowed = the reason) if the file is
///         missing or unreadable, is not a wflab checkpoint (wrong magic), has an unsupported
///         format version, is truncated or too long (expected and actual size are given), fails
///         the checksum (corrupt), is for another grid size or length of X, was made for a
///         different case (fingerprint mismatch), or holds a non-finite value.
[[nodiscard]] model::FlowState load_checkpoint(const std::filesystem::path& path, int expected_nx,
                                               int expected_ny, int expected_n,
                                               std::uint64_t expected_fingerprint,
                                               std::string_view key = "--load-state");

}  // namespace wflab::io
