#include "wflab/io/output.hpp"

#include <array>
#include <charconv>
#include <nlohmann/json.hpp>
#include <numbers>
#include <ostream>
#include <string_view>
#include <system_error>
#include <utility>

#include "wflab/core/assert.hpp"
#include "wflab/core/atomic_file.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/grid.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace wflab::io {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// Appends the shortest text that parses back to exactly `v`. Fixed notation is used for times:
/// shortest *general* form would print 1000000 as "1e+06".
void append_number(std::string& line, double v,
                   std::chars_format format = std::chars_format::general) {
  // Enough for any double in fixed notation (DBL_MAX has 309 integer digits).
  std::array<char, 400> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v, format);
  WFLAB_DEMAND(ec == std::errc{});
  line.append(buf.data(), end);
}

void append_int(std::string& line, long v) {
  std::array<char, 24> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  WFLAB_DEMAND(ec == std::errc{});
  line.append(buf.data(), end);
}

void write_line(std::ostream& os, const std::string& line) {
  os.write(line.data(), static_cast<std::streamsize>(line.size()));
}

bool is_plain_column_name(std::string_view name) {
  return !name.empty() && name.find_first_of(",\"\r\n") == std::string_view::npos;
}

}  // namespace

TimeseriesRecorder::TimeseriesRecorder(std::size_t n_turbines,
                                       std::vector<std::string> extra_columns)
    : n_turbines_(n_turbines), extra_columns_(std::move(extra_columns)) {
  WFLAB_DEMAND(n_turbines_ > 0);
  for (const auto& name : extra_columns_) WFLAB_DEMAND(is_plain_column_name(name));
}

void TimeseriesRecorder::record(double t_s, const model::TurbineOutputs& out,
                                const model::TurbineCommands& cmd,
                                std::span<const double> extra) {
  const std::size_t n = n_turbines_;
  WFLAB_DEMAND(out.power.size() == n && out.rotor_u.size() == n);
  WFLAB_DEMAND(out.thrust.size() == n && out.tower_moment.size() == n);
  WFLAB_DEMAND(cmd.ct_prime.size() == n && cmd.yaw.size() == n);
  WFLAB_DEMAND(extra.size() == extra_columns_.size());
  values_.push_back(t_s);
  values_.push_back(out.total_power());
  values_.insert(values_.end(), out.power.begin(), out.power.end());
  values_.insert(values_.end(), out.rotor_u.begin(), out.rotor_u.end());
  values_.insert(values_.end(), cmd.ct_prime.begin(), cmd.ct_prime.end());
  for (const double yaw_rad : cmd.yaw) values_.push_back(yaw_rad * kRadToDeg);
  values_.insert(values_.end(), out.thrust.begin(), out.thrust.end());
  values_.insert(values_.end(), out.tower_moment.begin(), out.tower_moment.end());
  values_.insert(values_.end(), extra.begin(), extra.end());
}

std::vector<std::string> TimeseriesRecorder::column_names() const {
  std::vector<std::string> names{"t_s", "P_total_W"};
  names.reserve(n_columns());
  const auto add_per_turbine = [&](const char* prefix, const char* suffix) {
    for (std::size_t t = 1; t <= n_turbines_; ++t) {
      names.push_back(prefix + std::to_string(t) + suffix);
    }
  };
  add_per_turbine("P_", "_W");
  add_per_turbine("U_", "_ms");
  add_per_turbine("CT_", "");
  add_per_turbine("yaw_", "_deg");
  add_per_turbine("F_", "_N");
  add_per_turbine("M_", "_Nm");
  names.insert(names.end(), extra_columns_.begin(), extra_columns_.end());
  return names;
}

std::span<const double> TimeseriesRecorder::row(std::size_t k) const {
  WFLAB_DEMAND(k < n_rows());
  return std::span<const double>(values_).subspan(k * n_columns(), n_columns());
}

void TimeseriesRecorder::write_csv(const std::filesystem::path& path) const {
  AtomicFileWriter writer(path);
  std::ostream& os = writer.stream();
  std::string line;
  for (const auto& name : column_names()) {
    if (!line.empty()) line += ',';
    line += name;
  }
  line += '\n';
  write_line(os, line);
  for (std::size_t k = 0; k < n_rows(); ++k) {
    const auto values = row(k);
    line.clear();
    append_number(line, values[0], std::chars_format::fixed);
    for (std::size_t c = 1; c < values.size(); ++c) {
      line += ',';
      append_number(line, values[c]);
    }
    line += '\n';
    write_line(os, line);
  }
  writer.commit();
}

void write_fields_csv(const std::filesystem::path& path, const model::Grid& grid,
                      const model::FlowState& state) {
  WFLAB_DEMAND(state.nx == grid.nx() && state.ny == grid.ny());
  const auto cells = static_cast<std::size_t>(grid.field_size());
  WFLAB_DEMAND(state.u.size() == cells && state.v.size() == cells);
  AtomicFileWriter writer(path);
  std::ostream& os = writer.stream();
  write_line(os, "i,j,x_m,y_m,u_ms,v_ms\n");
  std::string line;
  for (int i = 1; i <= grid.nx(); ++i) {
    for (int j = 1; j <= grid.ny(); ++j) {
      const auto k = static_cast<std::size_t>(grid.field(i, j));
      line.clear();
      append_int(line, i);
      line += ',';
      append_int(line, j);
      line += ',';
      append_number(line, grid.x(i));
      line += ',';
      append_number(line, grid.y(j));
      line += ',';
      append_number(line, state.u[k]);
      line += ',';
      append_number(line, state.v[k]);
      line += '\n';
      write_line(os, line);
    }
  }
  writer.commit();
}

void write_json(const std::filesystem::path& path, const nlohmann::json& doc, Durability durability) {
  std::string text = doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  text += '\n';
  write_file_atomically(path, text, durability);
}

}  // namespace wflab::io
