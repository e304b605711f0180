#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/io/output.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/grid.hpp"
#include "wflab/model/turbine_commands.hpp"

namespace fs = std::filesystem;
using wflab::ConfigError;
using wflab::io::TimeseriesRecorder;
using wflab::io::write_fields_csv;
using wflab::io::write_json;
using wflab::model::FlowState;
using wflab::model::Grid;
using wflab::model::TurbineCommands;
using wflab::model::TurbineOutputs;

namespace {

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  return cells;
}

double parse(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  EXPECT_EQ(*end, '\0') << "not a number: " << text;
  return v;
}

class Output : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wflab_test_output_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(Output, TimeseriesHeaderForTwoTurbines) {
  const TimeseriesRecorder rec(2);
  rec.write_csv(dir_ / "ts.csv");
  const auto lines = read_lines(dir_ / "ts.csv");
  ASSERT_EQ(lines.size(), 1U);
  EXPECT_EQ(lines[0], "t_s,P_total_W,P_1_W,P_2_W,U_1_ms,U_2_ms,CT_1,CT_2,yaw_1_deg,yaw_2_deg,F_1_N,F_2_N,M_1_Nm,M_2_Nm");
}

TEST_F(Output, TimeseriesHeaderAppendsExtraColumns) {
  const TimeseriesRecorder rec(2, {"P_ref_W", "sfo_iterations"});
  EXPECT_EQ(rec.n_columns(), 16U);
  rec.write_csv(dir_ / "ts.csv");
  EXPECT_EQ(read_lines(dir_ / "ts.csv").at(0),
            "t_s,P_total_W,P_1_W,P_2_W,U_1_ms,U_2_ms,CT_1,CT_2,yaw_1_deg,yaw_2_deg,F_1_N,F_2_N,M_1_Nm,M_2_Nm,P_ref_W,"
            "sfo_iterations");
}

TEST_F(Output, TimeseriesRowsParseBackExactly) {
  TimeseriesRecorder rec(2, {"P_ref_W"});
  const TurbineOutputs out1{{1.96189e6 + 0.1, 2.23417e6 / 3.0}, {7.9, 6.0 + 1.0 / 3.0}, {1.1e6, 4e5 / 3.0}, {9.9e7, 3.6e7 / 7.0}};
  const TurbineCommands cmd1{{2.0, 1.7}, {0.0, 0.3}};
  const double extra1[] = {4.5e6};
  rec.record(1.0, out1, cmd1, extra1);
  const TurbineOutputs out2{{1e-300, 0.0}, {8.0, 8.0}, {0.0, 1.0}, {0.0, 90.0}};
  const TurbineCommands cmd2{{0.1, 0.2}, {-std::numbers::pi / 6.0, 1e-9}};
  const double extra2[] = {0.1 + 0.2};
  rec.record(6000.0, out2, cmd2, extra2);
  rec.write_csv(dir_ / "ts.csv");

  const auto lines = read_lines(dir_ / "ts.csv");
  ASSERT_EQ(lines.size(), 3U);
  ASSERT_EQ(rec.n_rows(), 2U);
  for (std::size_t r = 0; r < 2; ++r) {
    const auto cells = split(lines[r + 1]);
    const auto expected = rec.row(r);
    ASSERT_EQ(cells.size(), expected.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      EXPECT_EQ(parse(cells[c]), expected[c]) << "row " << r << " column " << c;
    }
  }
  const auto first = split(lines[1]);
  EXPECT_EQ(first[0], "1");
  EXPECT_EQ(parse(first[1]), out1.power[0] + out1.power[1]);
  EXPECT_EQ(parse(first[2]), out1.power[0]);
  EXPECT_EQ(parse(first[5]), out1.rotor_u[1]);
  EXPECT_EQ(parse(first[7]), 1.7);
  EXPECT_NEAR(parse(first[9]), 0.3 * 180.0 / std::numbers::pi, 1e-12);
  const auto second = split(lines[2]);
  EXPECT_EQ(second[0], "6000");
  EXPECT_EQ(parse(first[11]), out1.thrust[1]);
  EXPECT_EQ(parse(first[13]), out1.tower_moment[1]);
  EXPECT_NEAR(parse(second[8]), -30.0, 1e-12);
  EXPECT_EQ(parse(second[14]), 0.1 + 0.2);
}

TEST_F(Output, TimeseriesIntegerTimesAreWrittenAsIntegers) {
  TimeseriesRecorder rec(1);
  const TurbineOutputs out{{1.0}, {1.0}, {1.0}, {1.0}};
  const TurbineCommands cmd = TurbineCommands::uniform(1, 2.0, 0.0);
  rec.record(0.0, out, cmd);
  rec.record(1e6, out, cmd);
  rec.record(0.5, out, cmd);
  rec.write_csv(dir_ / "ts.csv");
  const auto lines = read_lines(dir_ / "ts.csv");
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_EQ(split(lines[1])[0], "0");
  EXPECT_EQ(split(lines[2])[0], "1000000");
  EXPECT_EQ(split(lines[3])[0], "0.5");
}

TEST_F(Output, TimeseriesIntoMissingFolderIsAnIoError) {
  const TimeseriesRecorder rec(2);
  const fs::path target = dir_ / "missing" / "ts.csv";
  try {
    rec.write_csv(target);
    FAIL() << "expected IoError";
  } catch (const wflab::IoError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
}

TEST_F(Output, FieldsCsvHasOneRowPerGridPointInSpecOrder) {
  const Grid g(700.0, 600.0, 8, 7);
  FlowState s;
  s.nx = g.nx();
  s.ny = g.ny();
  const auto cells = static_cast<std::size_t>(g.field_size());
  s.u.assign(cells, 8.0);
  s.v.assign(cells, 0.0);
  s.p.assign(cells, 0.0);
  s.u[static_cast<std::size_t>(g.field(3, 5))] = 7.25;
  s.v[static_cast<std::size_t>(g.field(3, 5))] = -0.1;
  write_fields_csv(dir_ / "fields.csv", g, s);

  const auto lines = read_lines(dir_ / "fields.csv");
  ASSERT_EQ(lines.size(), 1U + 8U * 7U);
  EXPECT_EQ(lines[0], "i,j,x_m,y_m,u_ms,v_ms");
  EXPECT_EQ(lines[1], "1,1,0,0,8,0");
  EXPECT_EQ(split(lines[2])[1], "2");  // j fastest
  EXPECT_EQ(lines.back(), "8,7,700,600,8,0");
  const auto row = split(lines[1 + static_cast<std::size_t>(g.field(3, 5))]);
  ASSERT_EQ(row.size(), 6U);
  EXPECT_EQ(row[0], "3");
  EXPECT_EQ(row[1], "5");
  EXPECT_EQ(parse(row[2]), g.x(3));
  EXPECT_EQ(parse(row[3]), g.y(5));
  EXPECT_EQ(parse(row[4]), 7.25);
  EXPECT_EQ(parse(row[5]), -0.1);
}

TEST_F(Output, JsonIsPrettyPrintedAndReadsBack) {
  const nlohmann::json doc = {{"case", "paper_3x3"}, {"dt_s", 1.0}, {"turbines", {1, 2}}};
  write_json(dir_ / "run.json", doc);
  std::ifstream in(dir_ / "run.json");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(text.rfind("{\n  \"case\": \"paper_3x3\",\n", 0), 0U) << text;
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(nlohmann::json::parse(text), doc);
}

TEST_F(Output, JsonIntoMissingFolderIsAnIoError) {
  EXPECT_THROW(write_json(dir_ / "missing" / "run.json", nlohmann::json::object()), wflab::IoError);
}
