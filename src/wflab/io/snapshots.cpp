#include "wflab/io/snapshots.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <numbers>
#include <string_view>
#include <system_error>
#include <utility>

#include "wflab/core/assert.hpp"
#include "wflab/core/atomic_file.hpp"
#include "wflab/core/error.hpp"
#include "wflab/io/output.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace wflab::io {

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// The shortest text that reads back to `v` (as in output.cpp); fixed notation for times.
void append_number(std::string& s, double v, std::chars_format format = std::chars_format::general) {
  std::array<char, 400> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v, format);
  WFLAB_DEMAND(ec == std::errc{});
  s.append(buf.data(), end);
}

std::string padded(long step, int width) {
  std::string digits = std::to_string(step);
  if (static_cast<int>(digits.size()) < width) digits.insert(0, static_cast<std::size_t>(width) - digits.size(), '0');
  return digits;
}

std::filesystem::path sibling(const std::filesystem::path& target, std::string_view what) {
  std::string name(1, '.');  // appended piecewise: GCC 12 warns (-Wrestrict, falsely) on a chain of operator+
  name.append(target.filename().string()).append(1, '.').append(what).append(1, '.');
  name.append(std::to_string(::getpid()));
  return target.parent_path() / name;
}
}  // namespace

SnapshotWriter::SnapshotWriter(std::filesystem::path target, const model::Grid& grid, std::size_t n_turbines,
                               long every, long total_steps)
    : target_(std::move(target)),
      temp_(sibling(target_, "tmp")),
      grid_(grid),
      n_turbines_(n_turbines),
      every_(every),
      total_steps_(total_steps),
      width_(std::max(6, static_cast<int>(std::to_string(total_steps).size()))) {
  WFLAB_DEMAND(n_turbines_ > 0 && every_ > 0 && total_steps_ >= 0);
  std::error_code ec;
  std::filesystem::remove_all(temp_, ec);  // a stale folder of a killed process with our pid
  if (!std::filesystem::create_directory(temp_, ec) || ec)
    throw IoError(temp_.string(), "the folder cannot be created (" + ec.message() + ")");
  index_ = "step,t_s,file";
  for (std::size_t t = 1; t <= n_turbines_; ++t) index_ += ",CT_" + std::to_string(t);
  for (std::size_t t = 1; t <= n_turbines_; ++t) index_ += ",yaw_" + std::to_string(t) + "_deg";
  index_ += '\n';
}

SnapshotWriter::~SnapshotWriter() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(temp_, ec);
}

void SnapshotWriter::observe(long step, const model::FlowState& state, const model::TurbineCommands& applied) {
  WFLAB_DEMAND(!committed_);
  WFLAB_DEMAND(applied.ct_prime.size() == n_turbines_ && applied.yaw.size() == n_turbines_);
  if (step % every_ != 0 && step != total_steps_) return;
  const std::string file = "fields_" + padded(step, width_) + ".csv";
  write_fields_csv(temp_ / file, grid_, state);
  index_ += std::to_string(step);
  index_ += ',';
  append_number(index_, state.time_s, std::chars_format::fixed);
  index_ += ',' + file;
  for (double c : applied.ct_prime) index_ += ',', append_number(index_, c);
  for (double y : applied.yaw) index_ += ',', append_number(index_, y * kRadToDeg);
  index_ += '\n';
  ++count_;
}

void SnapshotWriter::commit() { commit(target_); }

void SnapshotWriter::commit(const std::filesystem::path& target) {
  WFLAB_DEMAND(!committed_);
  write_file_atomically(temp_ / "index.csv", index_);
  // Move the old folder aside first, so the target name never holds a mix of two runs.
  const std::filesystem::path old = sibling(target, "old");
  std::error_code ec;
  std::filesystem::remove_all(old, ec);
  if (std::filesystem::exists(target)) std::filesystem::rename(target, old, ec);
  if (!ec) std::filesystem::rename(temp_, target, ec);
  if (ec) throw IoError(target.string(), "the folder cannot be replaced (" + ec.message() + ")");
  committed_ = true;
  std::filesystem::remove_all(old, ec);
}

}  // namespace wflab::io
