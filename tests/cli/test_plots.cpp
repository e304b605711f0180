// python/wflab/plots.py on real output folders of the CLI: every figure of a single run and of a
// benchmark folder is written (non-empty PNG/MP4, no temporary files left), missing runs are
// skipped, and a folder with nothing to plot is an error. Needs /usr/bin/python3 with Debian's
// python3-matplotlib and python3-numpy, and ffmpeg (scripts/install_deps.sh); the test fails
// without them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../support/run_process.hpp"

namespace fs = std::filesystem;

namespace {
using Result = wflab::test_support::ProcessResult;
const auto run = wflab::test_support::run_process;

Result wflab_cli(const std::string& args) { return run(std::string(WFLAB_CLI) + " " + args + " --quiet"); }
Result plots(const std::string& args) {
  return run("/usr/bin/python3 " + std::string(WFLAB_SOURCE_DIR) + "/python/wflab/plots.py " + args);
}
std::string small_case() { return std::string(WFLAB_SOURCE_DIR) + "/cases/single_turbine_small.yaml"; }
std::string repo(const std::string& rel) { return std::string(WFLAB_SOURCE_DIR) + "/" + rel; }

// The first bytes of a PNG file, and of an MP4 (ISO base media: a box of type "ftyp").
std::string head(const fs::path& p, std::size_t n) {
  std::ifstream in(p, std::ios::binary);
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

void expect_figures(const fs::path& dir, const std::vector<std::string>& names) {
  for (const auto& name : names) {
    const fs::path p = dir / name;
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 1000u) << p;
    if (p.extension() == ".png") {
      EXPECT_EQ(head(p, 8), "\x89PNG\r\n\x1a\n") << p;
    } else if (p.extension() == ".mp4") {
      EXPECT_EQ(head(p, 8).substr(4), "ftyp") << p;
    }
  }
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "temporary file left: " << e.path();
}

class Plots : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wflab_plots_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};
}  // namespace

TEST_F(Plots, EveryFigureOfASingleRun) {
  ASSERT_EQ(wflab_cli("run --case " + small_case() + " --duration 20 --yaw 20 --snapshot-every 5 --out " + path("run")).code, 0);
  const Result r = plots(path("run") + " --out " + path("fig"));
  ASSERT_EQ(r.code, 0) << r.output;
  expect_figures(path("fig"), {"layout.png", "power.png", "inputs.png", "realtime_ratio.png", "u_field.png", "u_field.mp4"});
}

TEST_F(Plots, TheEstimationFiguresOfARunOnAnEstimate) {
  // A run on the EnKF's estimate with a drop-out: the estimate is kept beside the plant's
  // snapshots, and both estimation figures are drawn (issue 23 item 4).
  std::ofstream(path("est.yaml")) << "enkf: {members: 4}\n";
  std::ofstream(path("faults.yaml")) << "faults: [{type: dropout, turbine: 1, from_s: 5, to_s: 10}]\n";
  ASSERT_EQ(wflab_cli("run --case " + small_case() + " --duration 20 --controller sfo --estimator enkf --estimator-config " +
                      path("est.yaml") + " --faults " + path("faults.yaml") + " --snapshot-every 10 --out " + path("run"))
                .code,
            0);
  ASSERT_TRUE(fs::exists(path("run/estimate_snapshots/index.csv")));
  const Result r = plots(path("run") + " --out " + path("fig"));
  ASSERT_EQ(r.code, 0) << r.output;
  expect_figures(path("fig"), {"estimation.png", "estimation_fields.png"});
}

TEST_F(Plots, DefaultOutputFolderAndMissingOptionalFiles) {
  ASSERT_EQ(wflab_cli("run --case " + small_case() + " --duration 5 --out " + path("run")).code, 0);
  fs::remove(path("run/fields.csv"));
  const Result r = plots(path("run"));  // no snapshots, no fields.csv: skipped with a message
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("no snapshots/"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no fields.csv"), std::string::npos) << r.output;
  expect_figures(path("run/figures"), {"layout.png", "power.png", "inputs.png"});
  EXPECT_FALSE(fs::exists(path("run/figures/u_field.mp4")));
}

TEST_F(Plots, AFailedRunIsDrawnFromWhatItKept) {
  // C'_T = 10 makes the paper case diverge within 1000 s: the run keeps the steps and the
  // snapshots before the failure, and those are drawn (power up to the failure, the u field movie).
  const Result f = wflab_cli("run --case " + repo("cases/paper_3x3.yaml") + " --duration 1000 --ct 10 --snapshot-every 50 --out " +
                             path("run"));
  ASSERT_EQ(f.code, 3) << f.output;
  ASSERT_TRUE(fs::exists(path("run/failed_run_snapshots_before_failure/index.csv")));
  const Result r = plots(path("run") + " --out " + path("fig"));
  ASSERT_EQ(r.code, 0) << r.output;
  expect_figures(path("fig"), {"power.png", "inputs.png", "u_field.png", "u_field.mp4"});
}

TEST_F(Plots, FoldersWithNothingToPlotAreErrors) {
  fs::create_directories(path("empty"));
  EXPECT_EQ(plots(path("empty")).code, 2);
  EXPECT_EQ(plots(path("missing")).code, 2);
  EXPECT_EQ(plots("--bench " + path("empty")).code, 2);
  EXPECT_EQ(plots("").code, 2);
}

TEST_F(Plots, PaperFiguresOfABenchFolderWithMissingRuns) {
  // A benchmark folder as `wflab bench` lays it out, without the esc run.
  const std::string c = small_case();
  ASSERT_EQ(wflab_cli("run --case " + c + " --duration 30 --out " + path("b/spinup") + " --save-state " + path("s.ckp")).code, 0);
  const std::string from = " --duration 15 --load-state " + path("s.ckp");
  ASSERT_EQ(wflab_cli("run --case " + c + from + " --controller greedy --out " + path("b/greedy")).code, 0);
  ASSERT_EQ(wflab_cli("run --case " + c + from + " --controller sfo --snapshot-every 5 --out " + path("b/sfo")).code, 0);
  ASSERT_EQ(wflab_cli("run --case " + c + from + " --controller ampc_rti --set horizon_steps=8 --set control_horizon_steps=8"
                      " --snapshot-every 5 --out " + path("b/ampc_rti")).code, 0);
  const Result r = plots("--bench " + path("b") + " --out " + path("fig"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("no esc run"), std::string::npos) << r.output;
  expect_figures(path("fig"), {"fig1_layout.png", "fig2_power.png", "fig3_sfo_inputs.png", "fig4_realtime_ratio.png",
                               "fig5_u_fields.png", "fig6_ampc_flow.png", "sfo_u_field.mp4"});
}

TEST_F(Plots, ABenchFolderWithRunsWhoseOutputCannotBeReadIsStillDrawn) {
  // greedy's summary.json cut in half, the study run's timeseries with an empty cell (wflab bench
  // --debug-damage, fault injection): the bench records both as failed rows (exit 4), and the
  // figures of the runs that can be read are drawn, the damaged files noted.
  std::ofstream(path("case.yaml")) << "name: small\n"
                                       "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\n"
                                       "inflow: {u_ms: 8.0}\n"
                                       "turbine: {diameter_m: 100}\n"
                                       "solver: {linear_solver: gmres}\n"
                                       "farm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380}\n";
  const Result b = wflab_cli("bench --case " + path("case.yaml") + " --out " + path("bench") +
                             " --spinup 30 --only greedy,sfo,ampc_study_sfo --duration greedy=10 --duration sfo=5"
                             " --duration ampc_study_sfo=5 --debug-damage greedy=summary --debug-damage ampc_study_sfo=timeseries");
  ASSERT_EQ(b.code, 4) << b.output;
  const Result r = plots("--bench " + path("bench") + " --out " + path("fig"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("greedy/summary.json is not valid JSON"), std::string::npos) << r.output;
  expect_figures(path("fig"), {"fig2_power.png", "fig3_sfo_inputs.png"});
}

TEST_F(Plots, AScenarioBenchFolderGetsTheTrackingFigure) {
  // `wflab bench --scenario` with its quasi-static optimum (moving_optimum.json): the loads figure
  // and fig8_tracking.png (python/wflab/tracking_plots.py) beside the paper's.
  std::ofstream(path("ramp.yaml")) << "name: ramp\ndescription: test\nduration_s: 20\n"
                                      "inflow:\n  schedule:\n    - {t_s: 0, u_ms: 8}\n    - {t_s: 20, u_ms: 9}\n";
  const Result b = wflab_cli("bench --case " + small_case() + " --scenario " + path("ramp.yaml") +
                             " --spinup 20 --only sfo --optimum-every 10 --out " + path("b"));
  ASSERT_EQ(b.code, 0) << b.output;
  ASSERT_TRUE(fs::exists(path("b/moving_optimum.json")));
  const Result r = plots("--bench " + path("b") + " --out " + path("fig"));
  ASSERT_EQ(r.code, 0) << r.output;
  expect_figures(path("fig"), {"fig7_gain_vs_loads.png", "fig8_tracking.png"});
}
