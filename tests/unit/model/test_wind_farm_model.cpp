// WindFarmModel::state_from_vector: the fields of a solution vector, as step() builds them.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "wflab/model/wind_farm_model.hpp"
#include "../../support/small_cases.hpp"

using namespace wflab;

namespace {
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}
}  // namespace

TEST(WindFarmModel, StateFromVectorRebuildsTheFieldsOfAStep) {
  model::WindFarmModel m(test_support::small_two_turbine_case(), model::SolverOptions{});
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(2, 2.0, 0.2);
  for (int k = 0; k < 40; ++k) m.step(s, cmd);
  const auto r = m.state_from_vector(s.x);
  EXPECT_TRUE(same_bits(r.u, s.u));
  EXPECT_TRUE(same_bits(r.v, s.v));
  EXPECT_TRUE(same_bits(r.p, s.p));
  EXPECT_TRUE(same_bits(r.x, s.x));
  EXPECT_EQ(r.step, 0);
  EXPECT_EQ(r.time_s, 0.0);
}

TEST(WindFarmModel, SteppingARebuiltStateIsBitIdentical) {
  model::SolverOptions o;
  o.linear_solver = model::LinearSolverKind::klu;
  model::WindFarmModel m(test_support::small_two_turbine_case(), o);
  auto s = m.initial_state();
  const auto cmd = model::TurbineCommands::uniform(2, 1.7, -0.1);
  for (int k = 0; k < 25; ++k) m.step(s, cmd);
  auto r = m.state_from_vector(s.x);
  r.step = s.step;
  r.time_s = s.time_s;
  for (int k = 0; k < 5; ++k) {
    const auto a = m.step(s, cmd);
    const auto b = m.step(r, cmd);
    ASSERT_TRUE(same_bits(a.power, b.power));
  }
  EXPECT_TRUE(same_bits(r.u, s.u));
  EXPECT_TRUE(same_bits(r.x, s.x));
}
