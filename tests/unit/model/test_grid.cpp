#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"
#include "wflab/model/mixing_length.hpp"
#include "../../support/paper_case.hpp"

using namespace wflab::model;

TEST(Grid, UnknownCountsOfThePaperGrid) {
  const Grid g(2518.8, 1558.4, 50, 25);
  EXPECT_EQ(g.nu(), 1081);
  EXPECT_EQ(g.nv(), 1056);
  EXPECT_EQ(g.np(), 1102);
  EXPECT_EQ(g.n(), 3239);
  EXPECT_NEAR(g.dx(), 51.40408, 1e-5);
  EXPECT_NEAR(g.dy(), 64.93333, 1e-5);
}

TEST(Grid, PressureOrderingSkipsTheTwoEmptyCells) {
  const Grid g(100, 100, 8, 7);
  EXPECT_EQ(g.p_unknown(2, 2), g.nu() + g.nv());
  EXPECT_EQ(g.p_unknown(7, 2), -1);
  EXPECT_EQ(g.p_unknown(7, 6), -1);
  EXPECT_EQ(g.p_unknown(7, 3), g.p_unknown(6, 6) + 1);
  EXPECT_EQ(g.p_unknown(7, 5), g.n() - 1);
  EXPECT_EQ(g.u_unknown(3, 2), 0);
  EXPECT_EQ(g.u_unknown(2, 2), -1);
  EXPECT_EQ(g.v_unknown(2, 3), g.nu());
  EXPECT_EQ(g.v_unknown(2, 2), -1);
}

TEST(Layout, PaperTurbinesMapToTheSpecCells) {
  // spec/wfsim-model.md §6 table.
  const ModelParams p = wflab::test_support::paper_params();
  const Grid g(p.length_x, p.length_y, p.nx, p.ny);
  const auto cells = locate_rotors(g, p);
  const int cols[9] = {9, 9, 9, 21, 21, 21, 33, 33, 33};
  const int lo[9] = {18, 12, 6, 18, 12, 6, 18, 12, 6};
  for (int t = 0; t < 9; ++t) {
    EXPECT_EQ(cells[t].column, cols[t]) << "T" << t + 1;
    EXPECT_EQ(cells[t].j_lo, lo[t]) << "T" << t + 1;
    EXPECT_EQ(cells[t].j_hi, lo[t] + 2) << "T" << t + 1;
  }
}

TEST(Layout, ExactTiesBreakToTheSmallerIndex) {
  // spec §7.4: 45 m lies midway between Y_5 = 40 and Y_6 = 50.
  const Grid g(140, 120, 15, 13);
  const auto c = locate_rotor(g, {40, 60}, 30);
  EXPECT_EQ(c.column, 5);
  EXPECT_EQ(c.j_lo, 5);
  EXPECT_EQ(c.j_hi, 8);
}

TEST(MixingLength, PaperFieldMatchesSpecSection3) {
  const ModelParams p = wflab::test_support::paper_params();
  const Grid g(p.length_x, p.length_y, p.nx, p.ny);
  const auto l = mixing_length_field(g, p);
  double mx = 0;
  for (double x : l) mx = std::max(mx, x);
  EXPECT_NEAR(mx, 39.51, 0.005);
  // Top row, J = 18: zero up to i = 10, then 0.39, 1.91, 3.93, 6.00; 36.20 at i = 26, 39.12 at 39.
  EXPECT_EQ(l[g.field(10, 18)], 0.0);
  EXPECT_NEAR(l[g.field(11, 18)], 0.39, 0.005);
  EXPECT_NEAR(l[g.field(12, 18)], 1.91, 0.005);
  EXPECT_NEAR(l[g.field(13, 18)], 3.93, 0.005);
  EXPECT_NEAR(l[g.field(14, 18)], 6.00, 0.005);
  EXPECT_NEAR(l[g.field(26, 18)], 36.20, 0.005);
  EXPECT_NEAR(l[g.field(39, 18)], 39.12, 0.005);
  EXPECT_EQ(l[g.field(20, 16)], 0.0);
}

TEST(MixingLength, EqualsTheRampTestAtEveryPointForAnyDirection) {
  // The field skips the points outside each ramp's bounding box; it must equal the spec §3
  // definition evaluated at every point of the domain (bit for bit: the same sums), for rotated
  // frames too, with ramps that leave the domain.
  ModelParams p = wflab::test_support::paper_params();
  p.turbines.push_back({2400.0, 50.0});  // a ramp cut by the outlet and the lower edge
  const Grid g(p.length_x, p.length_y, p.nx, p.ny);
  for (const double theta : {0.0, 0.2, -0.2, 0.5, -1.2, 3.0}) {
    std::vector<double> raw(static_cast<std::size_t>(g.nx() * g.ny()), 0.0);
    for (std::size_t k = 0; k < p.turbines.size(); ++k)
      for (int i = 1; i <= g.nx(); ++i)
        for (int j = 1; j <= g.ny(); ++j) {
          const double dx = g.x_mid(i) - p.turbines[k].x, dy = g.y(j) - p.turbines[k].y;
          const double xr = dx * std::cos(theta) + dy * std::sin(theta), yr = -dx * std::sin(theta) + dy * std::cos(theta);
          if (xr > p.d_lower && xr < p.d_upper && yr > -p.diameter_of(k) / 2 && yr <= p.diameter_of(k) / 2)
            raw[g.field(i, j)] += (xr - p.d_lower) * p.lm_slope;
        }
    const auto l = mixing_length_field(g, p, theta);
    double nonzero = 0;
    for (int i = 1; i <= g.nx(); ++i)
      for (int j = 1; j <= g.ny(); ++j) {
        // The 3x3 disk kernel (sum 1) with zero padding, as spec §3.
        const double k0 = 0.3183098861837907, ke = 0.1453439474302194, kc = 0.02507858102383297;
        const double kern[3][3] = {{kc, ke, kc}, {ke, k0, ke}, {kc, ke, kc}};
        double acc = 0.0;
        for (int a = -1; a <= 1; ++a)
          for (int b = -1; b <= 1; ++b)
            if (i + a >= 1 && i + a <= g.nx() && j + b >= 1 && j + b <= g.ny())
              acc += kern[a + 1][b + 1] * raw[g.field(i + a, j + b)];
        EXPECT_EQ(l[g.field(i, j)], acc) << theta << " at " << i << ", " << j;
        nonzero += acc > 0;
      }
    EXPECT_GT(nonzero, 100) << theta;
  }
}
