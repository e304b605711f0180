// io/yaml_tree: YAML as ordered JSON for the readers above io/ (the sweep file), and a case file
// with fields set through the strict case reader.
#include "wflab/io/yaml_tree.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "wflab/core/error.hpp"

namespace fs = std::filesystem;
using namespace wflab;
using nlohmann::ordered_json;

TEST(YamlTree, ScalarsAreTypedUnlessQuotedAndKeysKeepTheirOrder) {
  const ordered_json j = io::yaml_to_json("zeta: 8\nalpha: '8'\nmid: 0.25\nflag: true\nword: sfo\nlist: [1, 2.5, x]\nnothing: ~\n", "t");
  ASSERT_TRUE(j.is_object());
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"zeta", "alpha", "mid", "flag", "word", "list", "nothing"}));
  EXPECT_TRUE(j["zeta"].is_number_integer());
  EXPECT_TRUE(j["alpha"].is_string());
  EXPECT_EQ(j["mid"].get<double>(), 0.25);
  EXPECT_TRUE(j["flag"].is_boolean());
  EXPECT_EQ(j["word"], "sfo");
  EXPECT_EQ(j["list"].dump(), "[1,2.5,\"x\"]");
  EXPECT_TRUE(j["nothing"].is_null());
  EXPECT_EQ(io::json_text(j["word"]), "sfo");
  EXPECT_EQ(io::json_text(j["list"]), "[1,2.5,\"x\"]");
}

TEST(YamlTree, InvalidYamlNamesTheSourceAndTheLine) {
  try {
    (void)io::yaml_to_json("a: 1\nb: [2,\n", "sweep.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sweep.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("not valid YAML"), std::string::npos) << what;
    EXPECT_NE(what.find("line"), std::string::npos) << what;
  }
  EXPECT_THROW((void)io::load_yaml_as_json("/nonexistent/sweep.yaml"), ConfigError);
}

TEST(YamlTree, CaseFieldsAreSetThroughTheStrictReader) {
  const fs::path f = fs::temp_directory_path() / "wflab_yaml_tree_case.yaml";
  std::ofstream(f) << "name: t\ndomain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\ninflow: {u_ms: 8.0}\n"
                      "turbine: {diameter_m: 100}\nfarm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n";
  const auto c = io::load_case_with_fields(f.string(), {{"inflow.u_ms", 9.5}, {"domain.nx", 40}});
  EXPECT_EQ(c.model.u_inf, 9.5);
  EXPECT_EQ(c.model.nx, 40);
  try {
    (void)io::load_case_with_fields(f.string(), {{"inflow.u_msx", 9.5}});
    FAIL() << "an unknown case field was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("u_msx"), std::string::npos) << e.what();
  }
  try {
    (void)io::load_case_with_fields(f.string(), {{"inflow.u_ms", "fast"}});
    FAIL() << "a string speed was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fast"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)io::load_case_with_fields("/nonexistent/case.yaml", {}), ConfigError);
  fs::remove(f);
}
