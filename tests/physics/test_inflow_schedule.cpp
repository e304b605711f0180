// Time-varying inflow (spec/wfsim-model.md §10) against facts that do not come from the code
// under test: a constant schedule is the case's inflow (bit for bit), a constant oblique schedule
// is a case built with that inflow (bit for bit, incl. the rotated mixing length, in the plant
// and in the linearisation), a speed step with no turbines travels downstream and settles at the
// new free stream, a resumed run continues the schedule.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "../support/config_issues.hpp"
#include "../support/small_cases.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/checkpoint.hpp"
#include "wflab/io/inflow_schedule.hpp"
#include "wflab/model/linearization.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;
using model::FlowState;
using model::InflowSchedule;
using model::TurbineCommands;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

solver::SolverOptions gmres() { return {}; }

bool same_state(const FlowState& a, const FlowState& b) {
  return a.u == b.u && a.v == b.v && a.p == b.p && a.x == b.x && a.time_s == b.time_s;
}

TEST(InflowSchedule, ValuesAreHeldOutsideAndLinearBetweenPoints) {
  const InflowSchedule s{{{10, 8, 0}, {20, 10, 1}, {30, 10, 1}}};
  EXPECT_EQ(s.at(-5).first, 8.0);
  EXPECT_EQ(s.at(10).first, 8.0);
  EXPECT_EQ(s.at(15).first, 9.0);
  EXPECT_EQ(s.at(15).second, 0.5);
  EXPECT_EQ(s.at(20).first, 10.0);
  EXPECT_EQ(s.at(27.5).second, 1.0);
  EXPECT_EQ(s.at(1e9).first, 10.0);
}

TEST(InflowSchedule, AConstantScheduleEqualToTheCaseInflowIsBitIdentical) {
  auto p = test_support::small_two_turbine_case();
  model::ModelParams ps = p;
  ps.inflow_schedule = {{{0, p.u_inf, p.v_inf}, {500, p.u_inf, p.v_inf}}};
  model::WindFarmModel a(p, gmres()), b(ps, gmres());
  FlowState sa = a.initial_state(), sb = b.initial_state();
  const TurbineCommands q{{2.0, 1.5}, {10 * kDeg, 0.0}};
  for (int k = 0; k < 200; ++k) {
    const auto oa = a.step(sa, q);
    const auto ob = b.step(sb, q);
    ASSERT_EQ(oa.power, ob.power) << "step " << k + 1;
  }
  EXPECT_TRUE(same_state(sa, sb));
}

TEST(InflowSchedule, AConstantScheduleIsBitIdenticalInTheClosedLoopWithSfo) {
  io::CaseConfig c;
  c.name = "small";
  c.model = test_support::small_two_turbine_case();
  io::CaseConfig cs = c;
  cs.model.inflow_schedule = {{{0, 8.0, 0.0}}};
  harness::RunResult r[2];
  for (int i = 0; i < 2; ++i) {
    harness::RunRequest req;
    req.config = i == 0 ? c : cs;
    req.controller_name = "sfo";
    req.steps = 30;
    control::Settings s("sfo");
    auto ctrl = control::make_controller("sfo", s);
    r[i] = harness::run_case(req, *ctrl);
  }
  ASSERT_EQ(r[0].timeseries.n_rows(), 30u);
  const auto names = r[0].timeseries.column_names();
  for (std::size_t k = 0; k < 30; ++k) {
    const auto a = r[0].timeseries.row(k), b = r[1].timeseries.row(k);
    for (std::size_t col = 0; col < names.size(); ++col) {
      if (names[col] != "update_s") {
        EXPECT_EQ(a[col], b[col]) << names[col] << " row " << k;
      }
    }
  }
  EXPECT_TRUE(same_state(r[0].final_state, r[1].final_state));
}

TEST(InflowSchedule, AConstantObliqueScheduleIsTheCaseWithThatInflow) {
  // The mixing length is rotated by tan(v/u) (spec §3): the schedule's model starts from the
  // case's v = 0 frame and must rebuild it from the inflow; the other model is built with it.
  auto p = test_support::small_two_turbine_case();
  const double u = 8.0 * std::cos(4 * kDeg), v = 8.0 * std::sin(4 * kDeg);
  model::ModelParams native = p;
  native.u_inf = u;
  native.v_inf = v;
  model::ModelParams scheduled = p;
  scheduled.inflow_schedule = {{{0, u, v}}};
  model::WindFarmModel a(native, gmres()), b(scheduled, gmres());
  FlowState sa = a.initial_state(), sb = b.initial_state();
  const TurbineCommands q{{2.0, 2.0}, {0.0, 0.0}};
  for (int k = 0; k < 150; ++k) ASSERT_EQ(a.step(sa, q).power, b.step(sb, q).power) << "step " << k + 1;
  EXPECT_TRUE(same_state(sa, sb));
  // And the flow is not the v = 0 one: the direction reached the wakes.
  model::WindFarmModel c(p, gmres());
  FlowState sc = c.initial_state();
  for (int k = 0; k < 150; ++k) c.step(sc, q);
  EXPECT_GT(std::abs(c.outputs(sc, q).power[1] - b.outputs(sb, q).power[1]), 1e3);

  // The linearisation of a model whose schedule turns from 0 to 4 deg, at a point under the 4 deg
  // inflow, is the one of the model built for 4 deg (its patterns hold more explicit zeros).
  solver::SolverOptions klu;
  klu.linear_solver = solver::LinearSolverKind::klu;
  model::ModelParams turning = p;
  turning.inflow_schedule = {{{0, 8.0, 0.0}, {100, u, v}}};
  model::WindFarmModel mn(native, klu), mt(turning, klu);
  model::Linearization ln(mn), lt(mt);
  const Eigen::MatrixXd kn(ln.assemble_steady_jacobian(sa, q));
  const Eigen::MatrixXd kt(lt.assemble_steady_jacobian(sa, q));
  EXPECT_TRUE(kn == kt);
  const Eigen::MatrixXd an(ln.assemble_state_matrix(sa, q, sa.x));
  const Eigen::MatrixXd at(lt.assemble_state_matrix(sa, q, sa.x));
  EXPECT_TRUE(an == at);
  EXPECT_GT(lt.steady_jacobian().nonZeros(), ln.steady_jacobian().nonZeros());
  // A model whose case never turns refuses a point it cannot linearise, rather than drop terms.
  model::WindFarmModel m0(p, klu);
  model::Linearization l0(m0);
  EXPECT_THROW((void)l0.assemble_steady_jacobian(sa, q), ConfigError);
}

TEST(InflowSchedule, WithNoTurbinesASpeedStepTravelsDownstreamAndSettlesAtTheNewFreeStream) {
  model::ModelParams p;  // the paper's domain, no turbines
  p.inflow_schedule = {{{20, 8.0, 0.0}, {21, 10.0, 0.0}}};
  model::WindFarmModel m(p, gmres());
  FlowState s = m.initial_state();
  const TurbineCommands none;
  const auto& g = m.grid();
  const int jc = (g.ny() + 1) / 2;
  auto u_at = [&](int i) { return s.u[static_cast<std::size_t>(g.field(i, jc))]; };
  for (int k = 0; k < 21; ++k) m.step(s, none);
  for (int i = 1; i <= g.nx(); ++i) ASSERT_EQ(s.u[static_cast<std::size_t>(g.field(i, jc))], 8.0);  // nothing before the step
  for (int k = 0; k < 40; ++k) m.step(s, none);
  // 40 s after the step: the front is on its way, faster upstream than downstream.
  EXPECT_EQ(u_at(2), 10.0);
  for (int i = 3; i < g.nx(); ++i) EXPECT_GE(u_at(i - 1), u_at(i) - 1e-12) << "column " << i;
  EXPECT_GT(u_at(5), 9.0);
  EXPECT_LT(u_at(g.nx() - 1), 8.5);
  for (int k = 0; k < 2000; ++k) m.step(s, none);
  double du = 0, dv = 0;
  for (std::size_t f = 0; f < s.u.size(); ++f) du = std::max(du, std::abs(s.u[f] - 10.0)), dv = std::max(dv, std::abs(s.v[f]));
  EXPECT_LT(du, 1e-8);
  EXPECT_LT(dv, 1e-8);
}

TEST(InflowSchedule, AResumedRunContinuesTheScheduleBitForBit) {
  io::CaseConfig c;
  c.name = "ramp";
  c.model = test_support::small_two_turbine_case();
  c.model.inflow_schedule = {{{0, 8.0, 0.0}, {100, 8.0, 0.0}, {160, 9.5, 0.3}}};
  model::WindFarmModel m(c.model, gmres());
  const TurbineCommands q{{2.0, 2.0}, {0.0, 0.0}};
  FlowState straight = m.initial_state();
  for (int k = 0; k < 200; ++k) m.step(straight, q);
  FlowState first = m.initial_state();
  for (int k = 0; k < 130; ++k) m.step(first, q);
  const auto path = std::filesystem::temp_directory_path() / "wflab_inflow_resume.ckp";
  io::save_checkpoint(path, first, io::physics_fingerprint(c.model));
  // A fresh model loads it (the fingerprint ignores the schedule) and goes on.
  model::WindFarmModel m2(c.model, gmres());
  FlowState resumed = io::load_checkpoint(path, m2.grid().nx(), m2.grid().ny(), m2.grid().n(),
                                          io::physics_fingerprint(test_support::small_two_turbine_case()));
  std::filesystem::remove(path);
  for (int k = 0; k < 70; ++k) m2.step(resumed, q);
  EXPECT_TRUE(same_state(straight, resumed));
  EXPECT_EQ(m2.inflow_at(resumed.time_s).first, 9.5);
}

TEST(InflowSchedule, TheTimeseriesRecordsTheInflowOfEveryStep) {
  io::CaseConfig c;
  c.name = "ramp";
  c.model = test_support::small_two_turbine_case();
  c.model.inflow_schedule = {{{2, 8.0, 0.0}, {6, 10.0, 0.4}}};
  harness::RunRequest req;
  req.config = c;
  req.controller_name = "greedy";
  req.steps = 8;
  req.compare_with_greedy = false;
  control::Settings s("greedy");
  auto g = control::make_controller("greedy", s);
  const auto r = harness::run_case(req, *g);
  const auto names = r.timeseries.column_names();
  const auto col = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  // Row k (step from t = k-1 to k) holds the inflow at its start, t = k-1.
  const double expect_u[8] = {8, 8, 8, 8.5, 9, 9.5, 10, 10};
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(r.timeseries.row(k)[static_cast<std::size_t>(col("inflow_u_ms"))], expect_u[k]) << k;
    EXPECT_DOUBLE_EQ(r.timeseries.row(k)[static_cast<std::size_t>(col("inflow_v_ms"))], (expect_u[k] - 8) * 0.2) << k;
  }
}

// ----- the case file and the CSV -----

std::string case_text(const std::string& inflow) {
  return "domain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\n"
         "inflow:\n" + inflow +
         "turbine: {diameter_m: 100}\n"
         "farm:\n  turbines:\n    - {x_m: 300, y_m: 420}\n";
}

using test_support::case_issues;
using test_support::has_issue;

TEST(InflowScheduleConfig, ASchedulePointIsUVOrSpeedAndDirectionAndRoundTrips) {
  const auto c = io::parse_case_yaml(case_text("  u_ms: 8\n  schedule:\n    - {t_s: 0, u_ms: 8}\n"
                                               "    - {t_s: 600, speed_ms: 10, direction_deg: 5}\n"),
                                     "test.yaml");
  ASSERT_EQ(c.model.inflow_schedule.points.size(), 2u);
  EXPECT_EQ(c.model.inflow_schedule.points[0], (model::InflowPoint{0, 8, 0}));
  EXPECT_DOUBLE_EQ(c.model.inflow_schedule.points[1].u, 10 * std::cos(5 * kDeg));
  EXPECT_DOUBLE_EQ(c.model.inflow_schedule.points[1].v, 10 * std::sin(5 * kDeg));
  EXPECT_EQ(io::parse_case_yaml(io::case_to_yaml(c), "again.yaml").model, c.model);
  // The fingerprint ignores it (a spin-up checkpoint starts a scheduled run).
  model::ModelParams plain = c.model;
  plain.inflow_schedule = {};
  EXPECT_EQ(io::physics_fingerprint(plain), io::physics_fingerprint(c.model));
}

TEST(InflowScheduleConfig, BadPointsAreNamedWithTheirRowAndValue) {
  const auto is = case_issues(case_text("  u_ms: 8\n  schedule:\n    - {t_s: 0, u_ms: 8}\n    - {t_s: 100, u_ms: 9}\n"
                                      "    - {t_s: 50, u_ms: 9}\n    - {t_s: 200, u_ms: -1}\n"
                                      "    - {t_s: 300, speed_ms: 8, direction_deg: 45}\n    - {t_s: 400, u_ms: 8, w_ms: 1}\n"));
  EXPECT_TRUE(has_issue(is, "inflow.schedule[2].t_s", "50")) << is.size();
  EXPECT_TRUE(has_issue(is, "inflow.schedule[3].u_ms", "-1"));
  EXPECT_TRUE(has_issue(is, "inflow.schedule[4].direction_deg", "45.0"));
  EXPECT_TRUE(has_issue(is, "inflow.schedule[5].w_ms", "1"));
  EXPECT_FALSE(case_issues(case_text("  u_ms: 8\n  schedule: []\n")).empty());
  EXPECT_FALSE(case_issues(case_text("  u_ms: 8\n  schedule: [{t_s: 0, u_ms: 8}]\n  schedule_file: x.csv\n")).empty());
}

TEST(InflowScheduleConfig, ACsvNamesTheLineAndColumnOfABadRow) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const auto good = write("wflab_inflow_good.csv", "t_s,speed_ms,direction_deg\n0,8,0\n100,10,-3\n");
  const auto s = io::read_inflow_csv(good, "--inflow");
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_DOUBLE_EQ(s.points[1].v, 10 * std::sin(-3 * kDeg));
  const auto bad = write("wflab_inflow_bad.csv", "t_s,u_ms,v_ms\n0,8,0\n100,9,0\n90,9,0\n120,-2,0\n");
  try {
    (void)io::read_inflow_csv(bad, "--inflow");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(has_issue(e.issues(), "--inflow " + bad + " line 4 column t_s", "90")) << e.what();
    EXPECT_TRUE(has_issue(e.issues(), "--inflow " + bad + " line 5 column u_ms", "-2")) << e.what();
  }
  const auto dir_bad = write("wflab_inflow_dir.csv", "t_s,speed_ms,direction_deg\n0,8,25\n");
  EXPECT_THROW((void)io::read_inflow_csv(dir_bad, "--inflow"), ConfigError);
  for (const char* f : {"wflab_inflow_good.csv", "wflab_inflow_bad.csv", "wflab_inflow_dir.csv"}) std::filesystem::remove(dir / f);
}

}  // namespace
