#pragma once
/// Test support for the CLI tests on the small two-turbine case (30 x 16 grid, milliseconds a
/// step): the case file's text, a fixture with the case written into its scratch folder, and a
/// column of a CSV file.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "scratch_dir.hpp"

namespace wflab::test_support {

/// The small two-turbine case (the second partly waked) as a case file, with `linear_solver`.
inline std::string small_two_turbine_yaml(const std::string& linear_solver = "gmres") {
  return "name: small\n"
         "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\n"
         "inflow: {u_ms: 8.0}\n"
         "turbine: {diameter_m: 100}\n"
         "solver: {linear_solver: " + linear_solver + "}\n"
         "farm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380}\n";
}

/// A scratch folder (ScratchDirTest) holding case.yaml, the small two-turbine case; out() is the
/// folder a command writes to (not created).
class SmallCaseCliTest : public ScratchDirTest {
 protected:
  explicit SmallCaseCliTest(std::string linear_solver = "gmres") : linear_solver_(std::move(linear_solver)) {}
  void SetUp() override {
    ScratchDirTest::SetUp();
    write("case.yaml", small_two_turbine_yaml(linear_solver_));
  }
  [[nodiscard]] std::string case_file() const { return path("case.yaml"); }
  [[nodiscard]] std::filesystem::path out() const { return dir_ / "out"; }

 private:
  std::string linear_solver_;
};

/// The column `name` of a CSV file with a header row, as numbers (empty if there is no such column).
inline std::vector<double> csv_column(const std::filesystem::path& csv, const std::string& name) {
  std::ifstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  long col = -1;
  for (long c = 0; std::getline(header, cell, ','); ++c)
    if (cell == name) col = c;
  std::vector<double> v;
  if (col < 0) return v;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (long c = 0; std::getline(row, cell, ','); ++c)
      if (c == col) v.push_back(std::stod(cell));
  }
  return v;
}

}  // namespace wflab::test_support
