#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "wflab/core/error.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/case_json.hpp"
#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"

using wflab::ConfigError;
using wflab::ConfigIssue;
using wflab::io::CaseConfig;
using wflab::io::parse_case_yaml;
using wflab::solver::LinearSolverKind;

namespace {

const std::string kCases = std::string(WFLAB_SOURCE_DIR) + "/cases/";

// A valid case in block style, one key per line, so tests can change single values.
// The grid is that of spec §7.4: dx = dy = 10 m.
const std::string kSmall = R"(name: small
domain:
  length_x_m: 140.0
  length_y_m: 120.0
  nx: 15
  ny: 13
time:
  dt_s: 1.0
  start_uniform: true
air:
  density_kg_m3: 1.2
inflow:
  u_ms: 8.0
  v_ms: 0.0
  p_init_pa: 0.0
turbine:
  diameter_m: 30.0
  force_scale: 1.9
  power_scale: 0.99
turbulence:
  lm_slope: 0.05
  d_lower_m: 140.0
  d_upper_m: 1000.0
solver:
  linear_solver: gmres
  max_it: 1
  max_it_steady: 50
  max_it_dyn: 1
  conv_eps: 1.0e-6
  krylov_rel_tol: 1.0e-12
  krylov_max_iter: 300
  krylov_restart: 60
farm:
  turbines:
    - {x_m: 40.0, y_m: 60.0}
)";

// text with the single occurrence of `from` replaced by `to`.
std::string edit(std::string text, std::string_view from, std::string_view to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "'" << from << "' not in the test case";
  if (pos == std::string::npos) return text;
  EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "'" << from << "' is not unique";
  return text.replace(pos, from.size(), to);
}

ConfigError error_for(const std::string& yaml) {
  try {
    (void)parse_case_yaml(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return ConfigError(std::vector<ConfigIssue>{});
}

// The issue with this key; checks its value and that `allowed` mentions every fragment, and
// that the message (what()) names the key and the value.
void expect_issue(const ConfigError& e, const std::string& key, const std::string& value,
                  const std::vector<std::string>& fragments = {}) {
  const auto& issues = e.issues();
  const auto it = std::find_if(issues.begin(), issues.end(),
                               [&](const ConfigIssue& i) { return i.key == key; });
  ASSERT_NE(it, issues.end()) << "no issue for key " << key << " in:\n" << e.what();
  EXPECT_EQ(it->value, value) << e.what();
  for (const auto& f : fragments)
    EXPECT_NE(it->allowed.find(f), std::string::npos) << "'" << f << "' not in: " << it->allowed;
  const std::string what = e.what();
  EXPECT_NE(what.find(key), std::string::npos) << what;
  EXPECT_NE(what.find(value), std::string::npos) << what;
}

// Exactly one issue, for this key.
void expect_single_issue(const std::string& yaml, const std::string& key, const std::string& value,
                         const std::vector<std::string>& fragments = {}) {
  const ConfigError e = error_for(yaml);
  EXPECT_EQ(e.issues().size(), 1u) << e.what();
  expect_issue(e, key, value, fragments);
}

std::string with_turbines(const std::string& list) {
  return edit(kSmall, "    - {x_m: 40.0, y_m: 60.0}\n", list);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Valid cases

TEST(CaseConfig, PaperCaseHasEveryValueOfSpecSection6) {
  const CaseConfig c = wflab::io::load_case_file(kCases + "paper_3x3.yaml");
  EXPECT_EQ(c.name, "paper_3x3");
  const auto& m = c.model;
  EXPECT_EQ(m.length_x, 2518.8);
  EXPECT_EQ(m.length_y, 1558.4);
  EXPECT_EQ(m.nx, 50);
  EXPECT_EQ(m.ny, 25);
  EXPECT_EQ(m.dt, 1.0);
  EXPECT_TRUE(m.start_uniform);
  EXPECT_EQ(m.rho, 1.2);
  EXPECT_EQ(m.u_inf, 8.0);
  EXPECT_EQ(m.v_inf, 0.0);
  EXPECT_EQ(m.p_init, 0.0);
  EXPECT_EQ(m.rotor_diameter, 126.4);
  EXPECT_EQ(m.force_scale, 1.9);
  EXPECT_EQ(m.power_scale, 0.99);
  EXPECT_EQ(m.lm_slope, 0.05);
  EXPECT_EQ(m.d_lower, 140.0);
  EXPECT_EQ(m.d_upper, 1000.0);
  EXPECT_EQ(c.solver.linear_solver, LinearSolverKind::gmres);
  EXPECT_EQ(c.solver.max_it, 1);
  EXPECT_EQ(c.solver.max_it_steady, 50);
  EXPECT_EQ(c.solver.max_it_dyn, 1);
  EXPECT_EQ(c.solver.conv_eps, 1e-6);
  EXPECT_EQ(c.solver.krylov_rel_tol, 1e-13);
  EXPECT_EQ(c.solver.krylov_max_iter, 300);
  EXPECT_EQ(c.solver.krylov_restart, 60);

  const std::vector<wflab::model::TurbinePosition> layout = {
      {404.8, 1158.4}, {402.4, 779.2},   {400.0, 400.0},  {1036.8, 1154.3}, {1034.4, 775.2},
      {1032.0, 396.0}, {1668.8, 1150.3}, {1666.3, 771.1}, {1663.9, 391.9}};
  EXPECT_EQ(m.turbines, layout);

  // ... and they land on the cells of the spec §6 table.
  const wflab::model::Grid g(m.length_x, m.length_y, m.nx, m.ny);
  const auto cells = wflab::model::locate_rotors(g, m);
  const int cols[9] = {9, 9, 9, 21, 21, 21, 33, 33, 33};
  const int lo[9] = {18, 12, 6, 18, 12, 6, 18, 12, 6};
  for (int t = 0; t < 9; ++t) {
    EXPECT_EQ(cells[t].column, cols[t]) << "T" << t + 1;
    EXPECT_EQ(cells[t].j_lo, lo[t]) << "T" << t + 1;
    EXPECT_EQ(cells[t].j_hi, lo[t] + 2) << "T" << t + 1;
  }
}

TEST(CaseConfig, PaperCaseEqualsTheModelParamsDefaults) {
  // ModelParams' defaults are documented as the paper's case; the two must not drift apart.
  const CaseConfig c = wflab::io::load_case_file(kCases + "paper_3x3.yaml");
  wflab::model::ModelParams expected;
  expected.turbines = c.model.turbines;
  EXPECT_EQ(c.model, expected);
  EXPECT_EQ(c.solver, wflab::solver::SolverOptions{});
}

TEST(CaseConfig, SingleTurbineSmallCaseIsTheSpec74Grid) {
  const CaseConfig c = wflab::io::load_case_file(kCases + "single_turbine_small.yaml");
  EXPECT_EQ(c.model.nx, 15);
  EXPECT_EQ(c.model.ny, 13);
  EXPECT_EQ(c.model.rotor_diameter, 30.0);
  ASSERT_EQ(c.model.turbines.size(), 1u);
  const wflab::model::Grid g(c.model.length_x, c.model.length_y, c.model.nx, c.model.ny);
  const auto cells = wflab::model::locate_rotor(g, c.model.turbines[0], c.model.rotor_diameter);
  EXPECT_EQ(cells.column, 5);
  EXPECT_EQ(cells.j_lo, 5);
  EXPECT_EQ(cells.j_hi, 8);
}

TEST(CaseConfig, NoTurbinesCaseIsLegal) {
  const CaseConfig c = wflab::io::load_case_file(kCases + "no_turbines.yaml");
  EXPECT_EQ(c.name, "no_turbines");
  EXPECT_TRUE(c.model.turbines.empty());
  EXPECT_EQ(c.model.nx, 50);
}

TEST(CaseConfig, OptionalKeysTakeTheStructDefaults) {
  const std::string yaml = R"(domain: {length_x_m: 140.0, length_y_m: 120.0, nx: 15, ny: 13}
inflow: {u_ms: 8.0}
turbine: {diameter_m: 30.0}
farm: {turbines: []}
)";
  const CaseConfig c = parse_case_yaml(yaml, "some/dir/minimal.yaml");
  EXPECT_EQ(c.name, "minimal");  // the stem of the source name
  wflab::model::ModelParams expected;
  expected.length_x = 140.0;
  expected.length_y = 120.0;
  expected.nx = 15;
  expected.ny = 13;
  expected.rotor_diameter = 30.0;
  EXPECT_EQ(c.model, expected);
  EXPECT_EQ(c.solver, wflab::solver::SolverOptions{});
}

TEST(CaseConfig, AcceptsTheYamlSpellingsOfNumbersAndBooleans) {
  std::string yaml = edit(kSmall, "  length_x_m: 140.0", "  length_x_m: 140");
  yaml = edit(yaml, "  conv_eps: 1.0e-6", "  conv_eps: 1e-6");
  yaml = edit(yaml, "  nx: 15", "  nx: +15");
  yaml = edit(yaml, "  start_uniform: true", "  start_uniform: False");
  yaml = edit(yaml, "  v_ms: 0.0", "  v_ms: -.5");
  const CaseConfig c = parse_case_yaml(yaml, "t.yaml");
  EXPECT_EQ(c.model.length_x, 140.0);
  EXPECT_EQ(c.solver.conv_eps, 1e-6);
  EXPECT_EQ(c.model.nx, 15);
  EXPECT_FALSE(c.model.start_uniform);
  EXPECT_EQ(c.model.v_inf, -0.5);
}

TEST(CaseConfig, TouchingRotorsThatShareOnlyTheSkippedLateralRowAreAccepted) {
  // Rows 5..8 at column 5 and rows 8..11 at column 6: the lateral force skips J_lo, so the v
  // cells are rows 6..8 and 9..11, and the u columns differ.
  const CaseConfig c = parse_case_yaml(
      with_turbines("    - {x_m: 40.0, y_m: 60.0}\n    - {x_m: 50.0, y_m: 90.0}\n"), "t.yaml");
  EXPECT_EQ(c.model.turbines.size(), 2u);
}

// ---------------------------------------------------------------------------------------------
// Round trips

TEST(CaseConfig, YamlRoundTripOfThePaperCaseIsExact) {
  const CaseConfig c = wflab::io::load_case_file(kCases + "paper_3x3.yaml");
  const std::string yaml = wflab::io::case_to_yaml(c);
  EXPECT_EQ(parse_case_yaml(yaml, "roundtrip.yaml"), c) << yaml;
}

TEST(CaseConfig, YamlRoundTripKeepsEveryFieldAndAnAwkwardName) {
  CaseConfig c;
  c.name = "odd \"name\": with #, \\ and\nnewline\ttab";
  auto& m = c.model;
  m.length_x = 1000.1;
  m.length_y = 0.1 + 0.2 + 700.0;  // not a short decimal
  m.nx = 40;
  m.ny = 30;
  m.dt = 0.5;
  m.start_uniform = false;
  m.rho = 1.225;
  m.u_inf = 11.4;
  m.v_inf = -0.3;
  m.p_init = 101325.0;
  m.rotor_diameter = 90.0;
  m.force_scale = 1.0 / 3.0;
  m.power_scale = 0.9;
  m.lm_slope = 0.0;
  m.d_lower = 0.0;
  m.d_upper = 1e3 + 1e-9;
  m.turbines = {{300.0, 350.05}, {600.0, 350.05}};
  auto& s = c.solver;
  s.linear_solver = LinearSolverKind::eigen_lu;
  s.max_it = 3;
  s.max_it_steady = 80;
  s.max_it_dyn = 2;
  s.conv_eps = 1e-8;
  s.krylov_rel_tol = 3e-10;
  s.krylov_max_iter = 77;
  s.krylov_restart = 20;
  s.krylov_preconditioner = wflab::solver::KrylovPreconditioner::simple;
  s.schur_solver = wflab::solver::SchurSolver::amg;
  ASSERT_TRUE(wflab::io::check_case(c).empty());
  const std::string yaml = wflab::io::case_to_yaml(c);
  EXPECT_EQ(parse_case_yaml(yaml, "roundtrip.yaml"), c) << yaml;

  c.model.turbines.clear();
  c.solver.linear_solver = LinearSolverKind::klu;
  EXPECT_EQ(parse_case_yaml(wflab::io::case_to_yaml(c), "roundtrip.yaml"), c);
}

TEST(CaseConfig, JsonHoldsTheResolvedConfigAndReadsBackAsYaml) {
  const CaseConfig c = wflab::io::load_case_file(kCases + "single_turbine_small.yaml");
  const nlohmann::json j = wflab::io::case_to_json(c);
  EXPECT_EQ(j.at("name"), "single_turbine_small");
  EXPECT_EQ(j.at("domain").at("nx"), 15);
  EXPECT_EQ(j.at("domain").at("length_x_m"), 140.0);
  // Keys the file leaves out are written with their defaults.
  EXPECT_EQ(j.at("solver").at("krylov_restart"), 60);
  EXPECT_EQ(j.at("solver").at("linear_solver"), "gmres");
  EXPECT_EQ(j.at("time").at("start_uniform"), true);
  ASSERT_EQ(j.at("farm").at("turbines").size(), 1u);
  EXPECT_EQ(j.at("farm").at("turbines")[0].at("y_m"), 60.0);
  EXPECT_EQ(parse_case_yaml(j.dump(2), "summary.json"), c);
}

// ---------------------------------------------------------------------------------------------
// Unknown keys

TEST(CaseConfigErrors, UnknownKeySuggestsTheClosestAndListsTheAllowed) {
  expect_single_issue(edit(kSmall, "  nx: 15\n", "  nx: 15\n  nxx: 16\n"), "domain.nxx", "16",
                      {"unknown key", "did you mean 'nx'?", "length_x_m, length_y_m, nx, ny"});
}

TEST(CaseConfigErrors, MisspeltSectionIsSuggested) {
  const ConfigError e = error_for(edit(kSmall, "turbulence:", "turbulance:"));
  expect_issue(e, "turbulance", "{lm_slope: 0.05, d_lower_m: 140.0, d_upper_m: 1000.0}",
               {"did you mean 'turbulence'?",
                "name, domain, time, air, inflow, turbine, turbulence, solver, farm"});
}

TEST(CaseConfigErrors, KeyWithoutItsUnitSuffixIsSuggested) {
  expect_single_issue(edit(kSmall, "  dt_s: 1.0", "  dt: 1.0"), "time.dt", "1.0",
                      {"did you mean 'dt_s'?"});
}

TEST(CaseConfigErrors, UnknownKeyWithNothingCloseListsTheAllowed) {
  const ConfigError e =
      error_for(edit(kSmall, "  density_kg_m3: 1.2", "  density_kg_m3: 1.2\n  humidity: 0.4"));
  expect_issue(e, "air.humidity", "0.4", {"unknown key (allowed in air: density_kg_m3)"});
  EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
}

TEST(CaseConfigErrors, UnknownKeyInATurbineEntry) {
  const ConfigError e =
      error_for(with_turbines("    - {x_m: 40.0, y_m: 60.0}\n    - {x_m: 90.0, y: 60.0}\n"));
  EXPECT_EQ(e.issues().size(), 2u) << e.what();
  expect_issue(e, "farm.turbines[1].y", "60.0", {"did you mean 'y_m'?", "x_m, y_m"});
  expect_issue(e, "farm.turbines[1].y_m", "", {"required key is missing"});
}

TEST(CaseConfigErrors, UnknownLinearSolverSuggestsTheClosest) {
  expect_single_issue(edit(kSmall, "  linear_solver: gmres", "  linear_solver: gmress"),
                      "solver.linear_solver", "gmress",
                      {"one of klu, eigen_lu, gmres", "did you mean 'gmres'?"});
}

TEST(CaseConfigErrors, UnknownPreconditionerSuggestsTheClosest) {
  expect_single_issue(edit(kSmall, "  krylov_restart: 60", "  krylov_restart: 60\n  krylov_preconditioner: lsc"),
                      "solver.krylov_preconditioner", "lsc",
                      {"one of lsc_ilu0, simple", "did you mean 'lsc_ilu0'?"});
  const CaseConfig c = parse_case_yaml(edit(kSmall, "  krylov_restart: 60", "  krylov_restart: 60\n  krylov_preconditioner: simple"),
                                       "simple.yaml");
  EXPECT_EQ(c.solver.krylov_preconditioner, wflab::solver::KrylovPreconditioner::simple);
}

TEST(CaseConfigErrors, UnknownSchurSolverSuggestsTheClosest) {
  expect_single_issue(edit(kSmall, "  krylov_restart: 60", "  krylov_restart: 60\n  schur_solver: amgg"),
                      "solver.schur_solver", "amgg", {"one of cholesky, amg", "did you mean 'amg'?"});
  const CaseConfig c =
      parse_case_yaml(edit(kSmall, "  krylov_restart: 60", "  krylov_restart: 60\n  schur_solver: amg"), "amg.yaml");
  EXPECT_EQ(c.solver.schur_solver, wflab::solver::SchurSolver::amg);
  EXPECT_EQ(wflab::io::case_to_json(c).at("solver").at("schur_solver"), "amg");
}

TEST(CaseConfigErrors, OutOfRangeEnumValueIsNamed) {
  CaseConfig c = wflab::io::load_case_file(kCases + "single_turbine_small.yaml");
  c.solver.schur_solver = static_cast<wflab::solver::SchurSolver>(7);
  const auto issues = wflab::io::check_case(c);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].key, "solver.schur_solver");
  EXPECT_EQ(issues[0].value, "7");
}

// A checkpoint names the physics it was made for by a fingerprint; solver settings are not
// physics. The paper case's value is the one checkpoints of earlier wflab versions carry
// (0x70899e5cf4342317, read from a greedy spin-up checkpoint written before the solver section
// gained krylov_preconditioner): they must still load.
TEST(CaseConfig, PhysicsFingerprintIgnoresSolverSettingsAndKeepsOldCheckpointsValid) {
  const CaseConfig paper = wflab::io::load_case_file(kCases + "paper_3x3.yaml");
  EXPECT_EQ(wflab::io::physics_fingerprint(paper.model), 0x70899e5cf4342317ULL);
}

// Hub heights (issue 25) turn the thrust into the tower-base moment proxy; the flow does not see
// them, so they leave the fingerprint alone, and they read and write back like the other rotor keys.
TEST(CaseConfig, HubHeightsAreReadWrittenBackAndOutsideTheFingerprint) {
  const CaseConfig paper = wflab::io::load_case_file(kCases + "paper_3x3.yaml");
  EXPECT_EQ(paper.model.hub_height, 90.0);  // the NREL 5 MW's, by default
  CaseConfig c = paper;
  c.model.hub_height = 119.0;
  c.model.turbines[4].hub_height = 150.0;
  EXPECT_EQ(c.model.hub_height_of(4), 150.0);
  EXPECT_EQ(c.model.hub_height_of(3), 119.0);
  EXPECT_EQ(wflab::io::physics_fingerprint(c.model), 0x70899e5cf4342317ULL);
  const std::string yaml = wflab::io::case_to_yaml(c);
  EXPECT_NE(yaml.find("hub_height_m: 150.0"), std::string::npos) << yaml;
  EXPECT_EQ(parse_case_yaml(yaml, "roundtrip.yaml"), c) << yaml;
  c.model.force_scale = 2.0;  // physics: a new fingerprint
  EXPECT_NE(wflab::io::physics_fingerprint(c.model), 0x70899e5cf4342317ULL);
}

TEST(CaseConfigErrors, HubHeightMustBePositive) {
  expect_single_issue(edit(kSmall, "  power_scale: 0.99", "  power_scale: 0.99\n  hub_height_m: -90"),
                      "turbine.hub_height_m", "-90", {"must be > 0"});
  expect_single_issue(with_turbines("    - {x_m: 40.0, y_m: 60.0, hub_height_m: 0}\n"), "farm.turbines[0].hub_height_m",
                      "0", {"must be > 0"});
}

TEST(CaseConfigErrors, DuplicateKey) {
  expect_single_issue(edit(kSmall, "  u_ms: 8.0\n", "  u_ms: 8.0\n  u_ms: 9.0\n"), "inflow.u_ms",
                      "9.0", {"duplicate key"});
}

// ---------------------------------------------------------------------------------------------
// Wrong types

TEST(CaseConfigErrors, QuotedNumberIsAString) {
  expect_single_issue(edit(kSmall, "  u_ms: 8.0", "  u_ms: \"8.0\""), "inflow.u_ms", "\"8.0\"",
                      {"expected a number, got a string"});
}

TEST(CaseConfigErrors, WordWhereANumberIsExpected) {
  expect_single_issue(edit(kSmall, "  length_y_m: 120.0", "  length_y_m: wide"),
                      "domain.length_y_m", "wide", {"expected a number"});
}

TEST(CaseConfigErrors, NonIntegerWhereAnIntegerIsExpected) {
  expect_single_issue(edit(kSmall, "  nx: 15", "  nx: 15.5"), "domain.nx", "15.5",
                      {"expected an integer, got a non-integer number"});
  expect_single_issue(edit(kSmall, "  krylov_restart: 60", "  krylov_restart: 60.0"),
                      "solver.krylov_restart", "60.0", {"expected an integer", "(write 60)"});
}

TEST(CaseConfigErrors, OnlyTrueAndFalseAreBooleans) {
  expect_single_issue(edit(kSmall, "  start_uniform: true", "  start_uniform: yes"),
                      "time.start_uniform", "yes", {"expected true or false"});
  expect_single_issue(edit(kSmall, "  start_uniform: true", "  start_uniform: 1"),
                      "time.start_uniform", "1", {"expected true or false"});
  expect_single_issue(edit(kSmall, "  start_uniform: true", "  start_uniform: 'true'"),
                      "time.start_uniform", "\"true\"", {"got a string"});
}

TEST(CaseConfigErrors, NonFiniteNumbers) {
  expect_single_issue(edit(kSmall, "  p_init_pa: 0.0", "  p_init_pa: .inf"), "inflow.p_init_pa",
                      ".inf", {"finite"});
  expect_single_issue(edit(kSmall, "  v_ms: 0.0", "  v_ms: nan"), "inflow.v_ms", "nan", {"finite"});
}

TEST(CaseConfigErrors, ListOrMappingWhereAScalarIsExpected) {
  expect_single_issue(edit(kSmall, "  dt_s: 1.0", "  dt_s: [1.0, 2.0]"), "time.dt_s", "[1.0, 2.0]",
                      {"expected a number, got a list"});
}

TEST(CaseConfigErrors, SectionThatIsNotAMapping) {
  const std::string yaml = edit(kSmall, "air:\n  density_kg_m3: 1.2\n", "air: 1.2\n");
  expect_single_issue(yaml, "air", "1.2", {"expected a mapping with keys density_kg_m3"});
}

TEST(CaseConfigErrors, TurbinesThatAreNotAList) {
  const std::string yaml =
      edit(kSmall, "  turbines:\n    - {x_m: 40.0, y_m: 60.0}\n", "  turbines: {x_m: 40.0}\n");
  expect_single_issue(yaml, "farm.turbines", "{x_m: 40.0}",
                      {"expected the list of turbines", "got a mapping"});
}

// ---------------------------------------------------------------------------------------------
// Missing keys

TEST(CaseConfigErrors, MissingRequiredKey) {
  expect_single_issue(edit(kSmall, "  ny: 13\n", ""), "domain.ny", "", {"required key is missing"});
}

TEST(CaseConfigErrors, MissingRequiredSection) {
  expect_single_issue(edit(kSmall, "inflow:\n  u_ms: 8.0\n  v_ms: 0.0\n  p_init_pa: 0.0\n", ""),
                      "inflow", "", {"required section", "u_ms"});
}

TEST(CaseConfigErrors, MissingTurbineListIsNotAnEmptyFarm) {
  const std::string yaml =
      edit(kSmall, "  turbines:\n    - {x_m: 40.0, y_m: 60.0}\n", "  turbines:\n");
  expect_single_issue(yaml, "farm.turbines", "", {"no value", "[] for none"});
}

TEST(CaseConfigErrors, MissingTurbineCoordinate) {
  expect_single_issue(with_turbines("    - {x_m: 40.0}\n"), "farm.turbines[0].y_m", "",
                      {"required key is missing"});
}

TEST(CaseConfigErrors, KeyWithoutAValue) {
  expect_single_issue(edit(kSmall, "  dt_s: 1.0", "  dt_s:"), "time.dt_s", "", {"no value"});
}

// ---------------------------------------------------------------------------------------------
// Out of range

TEST(CaseConfigErrors, EveryRangeRuleNamesKeyValueAndBound) {
  struct Case {
    const char* from;
    const char* to;
    const char* key;
    const char* value;
    const char* rule;
  };
  const Case cases[] = {
      {"  length_x_m: 140.0", "  length_x_m: 0", "domain.length_x_m", "0", "must be > 0"},
      {"  length_y_m: 120.0", "  length_y_m: -5.0", "domain.length_y_m", "-5.0", "must be > 0"},
      {"  nx: 15", "  nx: 5", "domain.nx", "5", "must be >= 6 (grid too small)"},
      {"  ny: 13", "  ny: 3", "domain.ny", "3", "must be >= 6 (grid too small)"},
      {"  dt_s: 1.0", "  dt_s: 0.0", "time.dt_s", "0.0", "must be > 0"},
      {"  density_kg_m3: 1.2", "  density_kg_m3: -1.2", "air.density_kg_m3", "-1.2", "must be > 0"},
      {"  u_ms: 8.0", "  u_ms: 0", "inflow.u_ms", "0", "must be > 0"},
      {"  diameter_m: 30.0", "  diameter_m: 0.0", "turbine.diameter_m", "0.0", "must be > 0"},
      {"  force_scale: 1.9", "  force_scale: 0", "turbine.force_scale", "0", "must be > 0"},
      {"  power_scale: 0.99", "  power_scale: -0.99", "turbine.power_scale", "-0.99",
       "must be > 0"},
      {"  lm_slope: 0.05", "  lm_slope: -0.01", "turbulence.lm_slope", "-0.01", "must be >= 0"},
      {"  d_lower_m: 140.0", "  d_lower_m: -1.0", "turbulence.d_lower_m", "-1.0", "must be >= 0"},
      {"  conv_eps: 1.0e-6", "  conv_eps: 0.0", "solver.conv_eps", "0.0", "must be > 0"},
      {"  max_it: 1", "  max_it: 0", "solver.max_it", "0", "must be >= 1"},
      {"  max_it_steady: 50", "  max_it_steady: 0", "solver.max_it_steady", "0", "must be >= 1"},
      {"  max_it_dyn: 1", "  max_it_dyn: -1", "solver.max_it_dyn", "-1", "must be >= 1"},
      {"  krylov_rel_tol: 1.0e-12", "  krylov_rel_tol: 1.0", "solver.krylov_rel_tol", "1.0",
       "must be in (0, 1)"},
      {"  krylov_rel_tol: 1.0e-12", "  krylov_rel_tol: 0", "solver.krylov_rel_tol", "0",
       "must be in (0, 1)"},
      {"  krylov_max_iter: 300", "  krylov_max_iter: 0", "solver.krylov_max_iter", "0",
       "must be >= 1"},
      {"  krylov_restart: 60", "  krylov_restart: 1", "solver.krylov_restart", "1", "must be >= 2"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.to);
    expect_single_issue(edit(kSmall, c.from, c.to), c.key, c.value, {c.rule});
  }
}

TEST(CaseConfigErrors, RampMustStartBeforeItEnds) {
  expect_single_issue(edit(kSmall, "  d_upper_m: 1000.0", "  d_upper_m: 100.0"),
                      "turbulence.d_lower_m", "140.0",
                      {"must be below turbulence.d_upper_m = 100.0 m"});
}

TEST(CaseConfigErrors, GridTooLarge) {
  const std::string yaml = edit(edit(kSmall, "  nx: 15", "  nx: 5000"), "  ny: 13", "  ny: 4000");
  expect_single_issue(yaml, "domain", "nx = 5000, ny = 4000", {"grid too large"});
}

// ---------------------------------------------------------------------------------------------
// Turbine placement

TEST(CaseConfigErrors, TurbineOutsideTheDomain) {
  expect_single_issue(with_turbines("    - {x_m: 5200.0, y_m: 60.0}\n"), "farm.turbines[0].x_m",
                      "5200.0", {"T1: ", "outside the domain [0, 140] m", "x_m must be in (15, 115] m"});
  expect_single_issue(with_turbines("    - {x_m: 40.0, y_m: -1}\n"), "farm.turbines[0].y_m", "-1",
                      {"outside the domain [0, 120] m", "y_m must be in (20, 90] m"});
}

TEST(CaseConfigErrors, TurbineColumnMustLeaveRoomForTheEquations) {
  // dx = 10 m: x = 10 -> i_t = 2 (not a u unknown); x = 120 -> i_t = 13, lateral force up to
  // v column 15 > nx-1 = 14. Allowed: x in (15, 115].
  expect_single_issue(with_turbines("    - {x_m: 10.0, y_m: 60.0}\n"), "farm.turbines[0].x_m",
                      "10.0", {"T1: the rotor is too close to the inflow edge", "turbine column i_t = 2 must be in 3..12",
                               "(15, 115] m"});
  expect_single_issue(with_turbines("    - {x_m: 120.0, y_m: 60.0}\n"), "farm.turbines[0].x_m",
                      "120.0", {"turbine column i_t = 13 must be in 3..12"});
  EXPECT_NO_THROW(
      (void)parse_case_yaml(with_turbines("    - {x_m: 115.0, y_m: 60.0}\n"), "t.yaml"));
}

TEST(CaseConfigErrors, TurbineRowsMustLeaveRoomForTheEquations) {
  // dy = 10 m, D = 30 m: y = 15 -> rows 1..4; y = 95 -> rows 9..12 (J_hi + 1 = 13 > ny-1 = 12).
  // Allowed: y in (20, 90].
  expect_single_issue(with_turbines("    - {x_m: 40.0, y_m: 15.0}\n"), "farm.turbines[0].y_m",
                      "15.0", {"T1: the rotor's cells reach the lower edge", "cell rows J_lo..J_hi = 1..4", "(20, 90] m"});
  expect_single_issue(with_turbines("    - {x_m: 40.0, y_m: 95.0}\n"), "farm.turbines[0].y_m",
                      "95.0", {"J_lo..J_hi = 9..12", "J_hi + 1 <= ny-1 = 12"});
}

TEST(CaseConfigErrors, RotorCoveringLessThanOneCell) {
  expect_single_issue(
      edit(kSmall, "  diameter_m: 30.0", "  diameter_m: 8.0"), "turbine.diameter_m", "8.0",
      {"rotor diameter D = 8 m covers less than one cell (dy = 10 m): refine ny to at least 16"});
}

TEST(CaseConfigErrors, TurbinesSharingThrustCellsNameBoth) {
  // Both in u column 5, rows 5..8 and 6..9.
  const ConfigError e =
      error_for(with_turbines("    - {x_m: 40.0, y_m: 60.0}\n    - {x_m: 40.0, y_m: 70.0}\n"));
  EXPECT_EQ(e.issues().size(), 1u) << e.what();
  expect_issue(e, "farm.turbines[1]", "{x_m: 40.0, y_m: 70.0}",
               {"T2: shares forcing cells with farm.turbines[0] (T1) = {x_m: 40.0, y_m: 60.0}", "u column 5", "5..8 and 6..9"});
}

TEST(CaseConfigErrors, TurbinesSharingLateralForceCellsNameBoth) {
  // Columns 5 and 7: lateral-force columns 5..7 and 7..9 overlap, rows 6..8 both.
  const ConfigError e =
      error_for(with_turbines("    - {x_m: 40.0, y_m: 60.0}\n    - {x_m: 60.0, y_m: 60.0}\n"));
  EXPECT_EQ(e.issues().size(), 1u) << e.what();
  expect_issue(e, "farm.turbines[1]", "{x_m: 60.0, y_m: 60.0}",
               {"farm.turbines[0]", "lateral forces", "v columns 5..7 and 7..9"});
  EXPECT_NO_THROW((void)parse_case_yaml(
      with_turbines("    - {x_m: 40.0, y_m: 60.0}\n    - {x_m: 70.0, y_m: 60.0}\n"), "t.yaml"));
}

// ---------------------------------------------------------------------------------------------
// All at once, files, typed configs

TEST(CaseConfigErrors, SeveralProblemsAreReportedTogether) {
  std::string yaml =
      with_turbines("    - {x_m: 40.0, y_m: 60.0}\n    - {x_m: 5200.0, y_m: 60.0}\n");
  yaml = edit(yaml, "  nx: 15\n", "  nx: 15\n  nxx: 16\n");
  yaml = edit(yaml, "  u_ms: 8.0", "  u_ms: \"8.0\"");
  yaml = edit(yaml, "  dt_s: 1.0", "  dt_s: -1.0");
  yaml = edit(yaml, "  krylov_restart: 60", "  krylov_restart: 1");
  yaml = edit(yaml, "  linear_solver: gmres", "  linear_solver: superlu");
  const ConfigError e = error_for(yaml);
  EXPECT_EQ(e.issues().size(), 6u) << e.what();
  expect_issue(e, "domain.nxx", "16", {"did you mean 'nx'?"});
  expect_issue(e, "inflow.u_ms", "\"8.0\"", {"got a string"});
  expect_issue(e, "time.dt_s", "-1.0", {"must be > 0"});
  expect_issue(e, "solver.krylov_restart", "1", {"must be >= 2"});
  expect_issue(e, "solver.linear_solver", "superlu", {"one of klu, eigen_lu, gmres"});
  expect_issue(e, "farm.turbines[1].x_m", "5200.0", {"outside the domain"});
  EXPECT_NE(std::string(e.what()).find("6 problems"), std::string::npos) << e.what();

  // Listed as the file reads, whether found while reading or by the value checks.
  std::vector<std::string> keys;
  for (const auto& i : e.issues()) keys.push_back(i.key);
  const std::vector<std::string> in_file_order{"domain.nxx",
                                               "time.dt_s",
                                               "inflow.u_ms",
                                               "solver.linear_solver",
                                               "solver.krylov_restart",
                                               "farm.turbines[1].x_m"};
  EXPECT_EQ(keys, in_file_order);
}

TEST(CaseConfigErrors, MissingKeysDoNotCascadeIntoPlacementErrors) {
  // Without ny the grid is unknown: report the missing key, not turbine cells computed from a
  // default ny.
  const ConfigError e =
      error_for(edit(with_turbines("    - {x_m: 40.0, y_m: 100.0}\n"), "  ny: 13\n", ""));
  EXPECT_EQ(e.issues().size(), 1u) << e.what();
  expect_issue(e, "domain.ny", "", {"required key is missing"});
}

TEST(CaseConfigErrors, MissingFileIsNamed) {
  const std::string path = kCases + "does_not_exist.yaml";
  try {
    (void)wflab::io::load_case_file(path);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.issues().size(), 1u);
    EXPECT_EQ(e.issues()[0].key, path);
    EXPECT_NE(std::string(e.what()).find("no such case file"), std::string::npos) << e.what();
  }
}

TEST(CaseConfigErrors, InvalidYamlGivesLineAndColumn) {
  const std::string yaml = "name: x\ndomain: {length_x_m: 140.0, nx: [15\ninflow: {u_ms: 8.0}\n";
  const ConfigError e = error_for(yaml);
  ASSERT_EQ(e.issues().size(), 1u);
  EXPECT_EQ(e.issues()[0].key, "test.yaml");
  const std::string what = e.what();
  EXPECT_NE(what.find("not valid YAML"), std::string::npos) << what;
  EXPECT_NE(what.find("line 3, column"), std::string::npos) << what;
}

TEST(CaseConfigErrors, MoreThanOneDocumentOrAnEmptyDocument) {
  expect_single_issue(kSmall + "---\nname: second\n", "test.yaml", "", {"2 YAML documents"});
  expect_single_issue("", "test.yaml", "", {"empty"});
  expect_single_issue("- 1\n- 2\n", "test.yaml", "[1, 2]", {"a case is a mapping"});
}

TEST(CaseConfigErrors, TypedConfigIsCheckedWithTheSameKeyPaths) {
  CaseConfig c;
  c.name = "typed";
  c.model.nx = 4;
  c.model.turbines = {{404.8, 1158.4}, {9000.0, 400.0}};
  c.solver.krylov_rel_tol = 2.0;
  // Being outside [0, Lx] needs only Lx; the cell rules need a valid grid and are skipped.
  EXPECT_EQ(wflab::io::check_case(c).size(), 3u);
  try {
    wflab::io::validate_case(c);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    expect_issue(e, "domain.nx", "4", {">= 6"});
    expect_issue(e, "solver.krylov_rel_tol", "2.0", {"in (0, 1)"});
    expect_issue(e, "farm.turbines[1].x_m", "9000.0", {"outside the domain"});
  }
  c.model.nx = 50;
  c.solver.krylov_rel_tol = 1e-12;
  c.model.turbines[1].x = 10.0;  // inside, but in u column 1
  const auto more = wflab::io::check_case(c);
  ASSERT_EQ(more.size(), 1u);
  EXPECT_EQ(more[0].key, "farm.turbines[1].x_m");
  EXPECT_EQ(more[0].value, "10.0");
  EXPECT_NE(more[0].allowed.find("i_t = 1"), std::string::npos) << more[0].allowed;
}
