// Farm and domain descriptions (io/case_layout.hpp): a grid farm and a margin domain resolve to
// the explicit case a user would have written by hand, and bad descriptions name their keys.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "wflab/io/case_config.hpp"
#include "../../support/config_issues.hpp"
#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"

using namespace wflab;

namespace {

using test_support::case_issues;
using test_support::has_issue;

TEST(CaseLayout, ThePapersFarmAsAGridHasThePaperCasesCells) {
  const auto paper = io::load_case_file(std::string(WFLAB_SOURCE_DIR) + "/cases/paper_3x3.yaml");
  const auto grid = io::parse_case_yaml(
      "domain: {length_x_m: 2518.8, length_y_m: 1558.4, nx: 50, ny: 25}\n"
      "inflow: {u_ms: 8.0}\nturbine: {diameter_m: 126.4}\n"
      "farm:\n  grid: {rows: 3, columns: 3, spacing_x_D: 5, spacing_y_D: 3, origin_x_m: 400, origin_y_m: 400}\n",
      "paper_grid.yaml");
  ASSERT_EQ(grid.model.turbines.size(), 9u);
  const model::Grid g(paper.model.length_x, paper.model.length_y, paper.model.nx, paper.model.ny);
  const auto a = model::locate_rotors(g, paper.model);
  const auto b = model::locate_rotors(g, grid.model);
  for (std::size_t t = 0; t < 9; ++t) {
    EXPECT_EQ(a[t].column, b[t].column) << "T" << t + 1;
    EXPECT_EQ(a[t].j_lo, b[t].j_lo) << "T" << t + 1;
    EXPECT_EQ(a[t].j_hi, b[t].j_hi) << "T" << t + 1;
  }
  // The paper's numbering: row by row from upstream, within a row from +y down.
  EXPECT_DOUBLE_EQ(grid.model.turbines[0].y, 400 + 2 * 3 * 126.4);
  EXPECT_DOUBLE_EQ(grid.model.turbines[2].y, 400);
  EXPECT_DOUBLE_EQ(grid.model.turbines[3].x, 400 + 5 * 126.4);
}

TEST(CaseLayout, AMarginDomainIsTheFarmsBoxPlusTheMarginsWithCellsNoLargerThanAsked) {
  const auto c = io::parse_case_yaml(
      "domain: {margin_upstream_D: 3, margin_downstream_D: 8, margin_lateral_D: 4, cell_x_D: 0.4, cell_y_D: 0.3}\n"
      "inflow: {u_ms: 8.0}\nturbine: {diameter_m: 100}\n"
      "farm:\n  grid: {rows: 4, columns: 2, spacing_x_D: 6, spacing_y_D: 4, stagger_y_D: 2}\n",
      "m.yaml");
  // x: 3 D + 3 x 6 D + 8 D; y: 4 D + (4 + 2) D + 4 D (the stagger widens the box).
  EXPECT_DOUBLE_EQ(c.model.length_x, 2900.0);
  EXPECT_DOUBLE_EQ(c.model.length_y, 1400.0);
  EXPECT_EQ(c.model.nx, static_cast<int>(std::ceil(2900.0 / 40.0)) + 1);
  EXPECT_EQ(c.model.ny, static_cast<int>(std::ceil(1400.0 / 30.0 - 1e-9)) + 1);
  EXPECT_LE(c.model.length_x / (c.model.nx - 1), 40.0 + 1e-9);
  EXPECT_LE(c.model.length_y / (c.model.ny - 1), 30.0 + 1e-9);
  double x0 = 1e9, y0 = 1e9;
  for (const auto& t : c.model.turbines) x0 = std::min(x0, t.x), y0 = std::min(y0, t.y);
  EXPECT_DOUBLE_EQ(x0, 300.0);
  EXPECT_DOUBLE_EQ(y0, 400.0);
  EXPECT_DOUBLE_EQ(c.model.turbines[2].y - c.model.turbines[0].y, 200.0);  // the 2nd row is shifted by 2 D
  // The resolved case reads back from its own YAML.
  EXPECT_EQ(io::parse_case_yaml(io::case_to_yaml(c), "again.yaml"), c);
}

TEST(CaseLayout, BadDescriptionsNameTheirKeys) {
  const std::string rest = "inflow: {u_ms: 8.0}\nturbine: {diameter_m: 100}\n";
  auto is = case_issues("domain: {length_x_m: 2000, length_y_m: 1000, nx: 40, ny: 20}\n" + rest +
                      "farm:\n  grid: {rows: 0, columns: 2, spacing_x_D: -5, spacing_y_D: 3, origin_x_m: 300, origin_y: 3}\n");
  EXPECT_TRUE(has_issue(is, "farm.grid.rows", "0"));
  EXPECT_TRUE(has_issue(is, "farm.grid.spacing_x_D", "-5"));
  EXPECT_TRUE(has_issue(is, "farm.grid.origin_y", "3"));
  EXPECT_TRUE(has_issue(is, "farm.grid.origin_y_m", ""));
  is = case_issues("domain: {margin_upstream_D: 3, margin_downstream_D: 8, margin_lateral_D: 3, cell_x_D: 0.4, nx: 50}\n" + rest +
                 "farm:\n  turbines: [{x_m: 0, y_m: 0}]\n");
  EXPECT_TRUE(has_issue(is, "domain.cell_y_D", ""));
  EXPECT_TRUE(has_issue(is, "domain.nx", "50"));
  is = case_issues("domain: {length_x_m: 2000, length_y_m: 1000, nx: 40, ny: 20}\n" + rest +
                 "farm:\n  turbines: []\n  grid: {rows: 1, columns: 1, spacing_x_D: 5, spacing_y_D: 3, origin_x_m: 300, origin_y_m: 300}\n");
  EXPECT_TRUE(has_issue(is, "farm.turbines"));
  // A grid that puts a rotor outside the equations: the turbine and its cells are named.
  is = case_issues("domain: {length_x_m: 2000, length_y_m: 1000, nx: 40, ny: 20}\n" + rest +
                 "farm:\n  grid: {rows: 2, columns: 1, spacing_x_D: 30, spacing_y_D: 3, origin_x_m: 300, origin_y_m: 500}\n");
  ASSERT_FALSE(is.empty());
  EXPECT_EQ(is.front().key.rfind("farm.turbines[1]", 0), 0u) << is.front().key;
}

}  // namespace
