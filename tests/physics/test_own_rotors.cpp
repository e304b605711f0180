// Turbines with their own rotor diameter, c_f and c_p (farm.turbines[i].diameter_m, force_scale,
// power_scale; an extension of WFSim, which has one of each per case). Facts that do not come from
// the per-turbine code: a rotor's own values act exactly as a case with those values; the mixing
// length of a farm is the sum of its turbines' (the ramp and the disk kernel are linear); own values
// equal to the case's change nothing. The derivatives with own rotors are checked against finite
// differences in test_linearization.cpp (Rotors/LinearizationFd.*/OwnRotors).
#include <gtest/gtest.h>

#include "../support/paper_case.hpp"
#include "../support/small_cases.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/model/layout.hpp"
#include "wflab/model/mixing_length.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;

namespace {
struct Result {
  model::FlowState state;
  model::TurbineOutputs out;
};

Result run(const model::ModelParams& p, int steps, const model::TurbineCommands& q) {
  model::WindFarmModel m(p, test_support::solver_options(solver::LinearSolverKind::klu));
  Result r{m.initial_state(), {}};
  for (int k = 0; k < steps; ++k) r.out = m.step(r.state, q);
  return r;
}
}  // namespace

TEST(OwnRotors, ARotorsOwnValuesActExactlyAsACaseWithThoseValues) {
  auto own = test_support::small_two_turbine_case();
  own.turbines = {{400, 400}};
  own.turbines[0].diameter = 200;
  own.turbines[0].force_scale = 1.4;
  own.turbines[0].power_scale = 0.8;
  auto plain = test_support::small_two_turbine_case();
  plain.turbines = {{400, 400}};
  plain.rotor_diameter = 200;
  plain.force_scale = 1.4;
  plain.power_scale = 0.8;
  const auto q = model::TurbineCommands::uniform(1, 1.8, 0.2);
  const Result a = run(own, 120, q), b = run(plain, 120, q);
  EXPECT_EQ(a.state.x, b.state.x);
  EXPECT_EQ(a.out.power, b.out.power);
  // And it is not the case's own D, c_f, c_p that acted.
  auto defaults = own;
  defaults.turbines[0] = {400, 400};
  EXPECT_NE(run(defaults, 120, q).out.power, a.out.power);
}

TEST(OwnRotors, OwnValuesEqualToTheCasesChangeNothing) {
  auto p = test_support::small_two_turbine_case();
  auto same = p;
  for (auto& t : same.turbines) t.diameter = p.rotor_diameter, t.force_scale = p.force_scale, t.power_scale = p.power_scale;
  const model::TurbineCommands q{{2.0, 1.5}, {0.1, 0.0}};
  const Result a = run(p, 80, q), b = run(same, 80, q);
  EXPECT_EQ(a.state.x, b.state.x);
  EXPECT_EQ(a.out.power, b.out.power);
}

TEST(OwnRotors, MixingLengthOfAFarmIsTheSumOfItsRotorsOwn) {
  auto farm = test_support::small_two_turbine_case();
  farm.turbines[0].diameter = 180;  // T2 keeps the case's D = 100 m
  auto first = farm, second = farm;
  first.turbines = {farm.turbines[0]};
  second.turbines = {farm.turbines[1]};
  const model::Grid g(farm.length_x, farm.length_y, farm.nx, farm.ny);
  const auto all = model::mixing_length_field(g, farm), a = model::mixing_length_field(g, first),
             b = model::mixing_length_field(g, second);
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < all.size(); ++i) diff = std::max(diff, std::abs(all[i] - a[i] - b[i])), scale = std::max(scale, all[i]);
  EXPECT_GT(scale, 0.0);
  EXPECT_LT(diff, 1e-12 * scale);
  // T1's wake is wider than with the case's D: more cells carry a mixing length.
  auto narrow = first;
  narrow.turbines[0].diameter.reset();
  const auto n = model::mixing_length_field(g, narrow);
  EXPECT_GT(std::count_if(a.begin(), a.end(), [](double l) { return l > 0; }),
            std::count_if(n.begin(), n.end(), [](double l) { return l > 0; }));
  // The rotor rows follow each rotor's own D.
  const auto rotors = model::locate_rotors(g, farm);
  EXPECT_EQ(rotors[0].j_lo, model::locate_rotor(g, farm.turbines[0], 180).j_lo);
  EXPECT_EQ(rotors[1].j_lo, model::locate_rotor(g, farm.turbines[1], 100).j_lo);
  EXPECT_GT(rotors[0].count(), rotors[1].count());
}

TEST(OwnRotors, CaseFileReadsWritesAndChecksThem) {
  const std::string base = "name: t\ndomain: {length_x_m: 1500, length_y_m: 800, nx: 30, ny: 16}\ninflow: {u_ms: 8}\n"
                           "turbine: {diameter_m: 100}\nfarm:\n  turbines:\n";
  const auto c = io::parse_case_yaml(base + "    - {x_m: 300, y_m: 420, diameter_m: 150, power_scale: 0.8}\n"
                                            "    - {x_m: 800, y_m: 380, force_scale: 1.2}\n",
                                     "t.yaml");
  EXPECT_EQ(c.model.diameter_of(0), 150);
  EXPECT_EQ(c.model.power_scale_of(0), 0.8);
  EXPECT_EQ(c.model.force_scale_of(0), c.model.force_scale);
  EXPECT_EQ(c.model.diameter_of(1), 100);
  EXPECT_EQ(c.model.force_scale_of(1), 1.2);
  EXPECT_EQ(io::parse_case_yaml(io::case_to_yaml(c), "again").model, c.model);  // written and read back
  auto error_of = [&](const std::string& turbines) {
    try {
      (void)io::parse_case_yaml(base + turbines, "t.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string negative = error_of("    - {x_m: 300, y_m: 420}\n    - {x_m: 800, y_m: 380, diameter_m: -5}\n");
  EXPECT_NE(negative.find("farm.turbines[1].diameter_m"), std::string::npos) << negative;
  EXPECT_NE(negative.find("> 0"), std::string::npos) << negative;
  const std::string typo = error_of("    - {x_m: 300, y_m: 420, diametre_m: 150}\n");
  EXPECT_NE(typo.find("diametre_m"), std::string::npos) << typo;
  EXPECT_NE(typo.find("diameter_m"), std::string::npos) << typo;
  const std::string too_big = error_of("    - {x_m: 300, y_m: 420, diameter_m: 700}\n");
  EXPECT_NE(too_big.find("farm.turbines[0].y_m"), std::string::npos) << too_big;
  EXPECT_NE(too_big.find("D = 700"), std::string::npos) << too_big;
  const std::string too_small = error_of("    - {x_m: 300, y_m: 420, diameter_m: 20}\n");
  EXPECT_NE(too_small.find("farm.turbines[0].diameter_m"), std::string::npos) << too_small;
}
