// WindFarmModel::state_from_vector: the fields of a solution vector, as step() builds them.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;

namespace {
model::ModelParams small_farm() {
  model::ModelParams p;
  p.length_x = 1500;
  p.length_y = 800;
  p.nx = 30;
  p.ny = 16;
  p.rotor_diameter = 100;
  p.turbines = {{300, 420}, {800, 380}};
  return p;
}
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}
}  // namespace

TEST(WindFarmModel, StateFromVectorRebuildsTheFieldsOfAStep) {
  model::WindFarmModel m(small_farm(), model::SolverOptions{});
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
  model::WindFarmModel m(small_farm(), o);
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
