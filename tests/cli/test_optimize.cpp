// `wflab optimize` end to end on a small case: its outputs, and bad input as exit 2 naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "../support/run_process.hpp"
#include "../support/small_case_cli.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using wflab::test_support::run_cli;

namespace {
class Optimize : public wflab::test_support::SmallCaseCliTest {
 protected:
  Optimize() : SmallCaseCliTest("klu") {}
  std::string args() const { return "optimize --case " + case_file() + " --out " + out().string() + " --quiet"; }
  void expect_bad(const std::string& extra, const std::vector<std::string>& fragments) {
    const auto r = run_cli(args() + " " + extra);
    EXPECT_EQ(r.code, 2) << extra << "\n" << r.output;
    for (const auto& f : fragments) EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in:\n" << r.output;
    EXPECT_FALSE(fs::exists(out() / "optimum.json")) << extra;
  }
};
}  // namespace

TEST_F(Optimize, WritesTheOptimumTheFieldAndEveryStart) {
  const auto r = run_cli(args() + " --starts 3 --seed 4 --objective sfo_cost --set p_ref_w=4e6 --no-figure --max-evaluations 40");
  ASSERT_EQ(r.code, 0) << r.output;
  const json d = json::parse(std::ifstream(out() / "optimum.json"));
  EXPECT_EQ(d["objective"], "sfo_cost");
  EXPECT_EQ(d["sfo_cost_weights"]["p_ref_w"], 4e6);
  ASSERT_EQ(d["starts"].size(), 3u);
  EXPECT_EQ(d["starts"][0]["name"], "greedy");
  EXPECT_EQ(d["starts"][1]["name"], "random_1");
  const json& b = d["best"];
  ASSERT_EQ(b["ct"].size(), 2u);
  EXPECT_TRUE(b["reachable"].get<bool>());
  EXPECT_LE(b["cost"].get<double>(), d["greedy"]["cost"].get<double>());
  for (const auto& s : d["starts"]) EXPECT_GE(s["cost"].get<double>(), b["cost"].get<double>() - 1e-15);
  EXPECT_LT(b["kkt_residual_relative"].get<double>(), 1e-4);
  EXPECT_TRUE(fs::exists(out() / "fields.csv"));
  // Started again from its own result, it stays there.
  const auto again = run_cli("optimize --case " + case_file() + " --out " + (dir_ / "again").string() +
                             " --quiet --no-figure --objective sfo_cost --set p_ref_w=4e6 --starts 2 --max-evaluations 40 --start " +
                             (out() / "optimum.json").string());
  ASSERT_EQ(again.code, 0) << again.output;
  const json d2 = json::parse(std::ifstream(dir_ / "again" / "optimum.json"));
  EXPECT_EQ(d2["starts"][1]["name"], "optimum_sfo_cost");
  EXPECT_NEAR(d2["starts"][1]["cost"].get<double>(), b["cost"].get<double>(), 1e-9 * b["cost"].get<double>());
}

namespace {
// optimum.json without its wall times (every "timing" object, and the build's commit).
json without_timing(json j) {
  if (j.is_object()) {
    j.erase("timing");
    for (auto& [key, value] : j.items()) value = without_timing(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_timing(value);
  }
  return j;
}
std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST_F(Optimize, OneAndTwoThreadsWriteTheSameResults) {
  std::vector<json> docs;
  for (const char* threads : {"1", "2"}) {
    const fs::path dir = dir_ / (std::string("threads_") + threads);
    const auto r = run_cli("optimize --case " + case_file() + " --out " + dir.string() +
                           " --quiet --no-figure --starts 3 --seed 4 --max-evaluations 10 --verify-steps 200 --threads " +
                           threads);
    ASSERT_EQ(r.code, 0) << r.output;
    docs.push_back(json::parse(std::ifstream(dir / "optimum.json")));
    EXPECT_EQ(docs.back()["timing"]["threads"], std::stoi(threads));
  }
  EXPECT_EQ(without_timing(docs[0]).dump(), without_timing(docs[1]).dump());
  EXPECT_EQ(read_text(dir_ / "threads_1" / "fields.csv"), read_text(dir_ / "threads_2" / "fields.csv"));
}

TEST_F(Optimize, BadInputIsExitCode2NamingTheKey) {
  expect_bad("--objective energy", {"--objective", "energy", "power", "sfo_cost"});
  expect_bad("--algorithm bfgs", {"--algorithm", "bfgs", "lbfgs"});
  expect_bad("--starts 0", {"--starts", "0"});
  expect_bad("--threads 0", {"--threads", "0"});
  expect_bad("--threads -2", {"--threads", "-2"});
  expect_bad("--max-evaluations 1", {"--max-evaluations", "1"});
  expect_bad("--start " + (dir_ / "nothing").string(), {"--start", "nothing"});
  expect_bad("--set mu=-1", {"mu", "-1"});
  expect_bad("--set frob=1", {"frob"});
  const auto r = run_cli("optimize --case " + (dir_ / "missing.yaml").string() + " --out " + out().string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;
}
