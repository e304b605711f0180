// harness::run_case as one unit: its greedy baseline reaches the caller's progress callback (so a
// caller can interrupt it: issue 26.4), and its folder is complete only when the run is
// (summary.json removed first, written last: issue 26.7); steps_for's range (issue 26.9).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "wflab/control/registry.hpp"
#include "wflab/core/error.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/io/run_folder.hpp"
#include "../../support/small_cases.hpp"

using namespace wflab;
namespace fs = std::filesystem;

namespace {
harness::RunRequest small_request(long steps) {
  harness::RunRequest r;
  r.config.name = "small";
  r.config.model = test_support::small_two_turbine_case();
  r.controller_name = "greedy";
  r.steps = steps;
  return r;
}

struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wflab_run_case_" + name);
  fs::remove_all(d);
  return d;
}
}  // namespace

TEST(RunCase, TheGreedyBaselineCallsProgressSoACallerCanStopIt) {
  const fs::path out = fresh_dir("baseline");
  harness::RunRequest req = small_request(6);
  req.out_dir = out;
  auto c = control::make_controller("greedy", control::Settings("greedy"));
  // First the whole run (k = 1..6), then the baseline, counting from 1 again.
  std::vector<long> seen;
  (void)harness::run_case(req, *c, [&](long k, long steps, const model::TurbineOutputs&) {
    EXPECT_EQ(steps, 6);
    seen.push_back(k);
  });
  EXPECT_EQ(seen, (std::vector<long>{1, 2, 3, 4, 5, 6, 1, 2, 3, 4, 5, 6}));
  // A callback that throws during the baseline stops the run: nothing is written.
  long calls = 0;
  EXPECT_THROW((void)harness::run_case(req, *c,
                                       [&](long, long, const model::TurbineOutputs&) {
                                         if (++calls == 9) throw Interrupted();  // the baseline's third step
                                       }),
               Interrupted);
  EXPECT_EQ(calls, 9);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(io::run_folder_complete(out));
  fs::remove_all(out);
}

TEST(RunCase, AFolderIsCompleteOnlyWhenItsRunIs) {
  const fs::path out = fresh_dir("folder");
  harness::RunRequest req = small_request(4);
  req.out_dir = out;
  req.compare_with_greedy = false;
  auto c = control::make_controller("greedy", control::Settings("greedy"));
  (void)harness::run_case(req, *c);
  ASSERT_TRUE(io::run_folder_complete(out));
  EXPECT_NO_THROW(io::require_complete_run_folder(out, "folder"));
  std::ofstream(out / "mine.txt") << "kept\n";
  // A run that stops in the folder (here: its callback throws after step 2) leaves it incomplete.
  EXPECT_THROW((void)harness::run_case(req, *c,
                                       [](long k, long, const model::TurbineOutputs&) {
                                         if (k == 2) throw Interrupted();
                                       }),
               Interrupted);
  EXPECT_FALSE(io::run_folder_complete(out));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(out / "mine.txt"));
  try {
    io::require_complete_run_folder(out, "folder");
    ADD_FAILURE() << "an incomplete folder was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.issues().at(0).key, "folder");
    EXPECT_EQ(e.issues().at(0).value, out.string());
    EXPECT_NE(std::string(e.what()).find("no summary.json"), std::string::npos) << e.what();
  }
  fs::remove_all(out);
}

TEST(RunCase, StepsForRefusesMoreStepsThanARunMayHave) {
  EXPECT_EQ(harness::steps_for(1e9, 1.0, "d"), 1'000'000'000L);
  for (double d : {1e9 + 1, 1e300, 9.3e18}) {
    try {
      (void)harness::steps_for(d, 1.0, "duration");
      ADD_FAILURE() << d << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.issues().at(0).key, "duration");
      EXPECT_NE(e.issues().at(0).allowed.find("at most 1000000000 steps"), std::string::npos) << e.what();
    }
  }
}
