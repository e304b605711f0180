#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "wflab/core/error.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/inflow_schedule.hpp"
#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"

namespace wflab::cli {

io::CaseConfig load_case(const std::string& case_file) {
  try {
    return io::load_case_file(case_file);
  } catch (const ConfigError& e) {
    std::vector<ConfigIssue> issues = e.issues();
    for (auto& i : issues)
      if (i.key.find(case_file) == std::string::npos) i.key = case_file + ": " + i.key;
    throw ConfigError(std::move(issues));
  }
}

int check_config_command(const std::string& case_file) {
  const io::CaseConfig c = load_case(case_file);
  const model::Grid g(c.model.length_x, c.model.length_y, c.model.nx, c.model.ny);
  std::printf("%s: ok (case '%s')\n", case_file.c_str(), c.name.c_str());
  std::printf("  grid %d x %d, dx = %.4g m, dy = %.4g m, %d unknowns (u %d, v %d, p %d)\n", g.nx(),
              g.ny(), g.dx(), g.dy(), g.n(), g.nu(), g.nv(), g.np());
  std::printf("  %zu turbines, D = %g m, linear solver %s\n", c.model.turbines.size(),
              c.model.rotor_diameter, std::string(solver::to_string(c.solver.linear_solver)).c_str());
  const double d = c.model.rotor_diameter;
  std::printf("  domain %g m x %g m = %.3g D x %.3g D, cells %.3g D x %.3g D (%.3g cells across a rotor)\n",
              g.length_x(), g.length_y(), g.length_x() / d, g.length_y() / d, g.dx() / d, g.dy() / d, d / g.dy());
  if (const auto& pts = c.model.inflow_schedule.points; !pts.empty()) {
    std::printf("  inflow schedule, %zu points (linear in between, held before the first and after the last):\n", pts.size());
    constexpr std::size_t kShown = 10;  // a long CSV schedule: its first points
    for (std::size_t r = 0; r < std::min(pts.size(), kShown); ++r)
      std::printf("    t = %g s: u = %g, v = %g m/s (speed %g m/s, direction %.4g deg)\n", pts[r].t_s, pts[r].u, pts[r].v,
                  std::hypot(pts[r].u, pts[r].v), std::atan2(pts[r].v, pts[r].u) * 180.0 / std::numbers::pi);
    if (pts.size() > kShown) std::printf("    ... %zu more, the last at t = %g s\n", pts.size() - kShown, pts.back().t_s);
  } else {
    std::printf("  inflow u = %g, v = %g m/s (constant)\n", c.model.u_inf, c.model.v_inf);
  }
  const auto rotors = model::locate_rotors(g, c.model);
  for (std::size_t t = 0; t < rotors.size(); ++t) {
    const auto& tp = c.model.turbines[t];
    std::string own;
    if (tp.diameter || tp.force_scale || tp.power_scale) {
      char b[160];
      std::snprintf(b, sizeof b, "; its own D = %g m, c_f = %g, c_p = %g", c.model.diameter_of(t), c.model.force_scale_of(t),
                    c.model.power_scale_of(t));
      own = b;
    }
    std::printf("  T%zu at (%g, %g) m: column %d, rotor rows %d..%d (%d cells)%s\n", t + 1, tp.x, tp.y, rotors[t].column,
                rotors[t].j_lo, rotors[t].j_hi, rotors[t].count(), own.c_str());
  }
  // Resolution warnings: legal cases that are likely not what the user wants.
  std::vector<std::string> warnings;
  char buf[256];
  if (const std::string w = io::inflow_overridden_by_schedule(c.model); !w.empty()) warnings.push_back(w);
  double d_min = c.model.turbines.empty() ? d : c.model.diameter_of(0);
  for (std::size_t t = 0; t < c.model.turbines.size(); ++t) d_min = std::min(d_min, c.model.diameter_of(t));
  if (!rotors.empty() && d_min / g.dy() < 2.0 - 1e-9) {
    std::snprintf(buf, sizeof buf, "a rotor spans %.3g cells in y (< 2): the wake's shape is resolved coarsely", d_min / g.dy());
    warnings.emplace_back(buf);
  }
  if (!rotors.empty() && g.dx() > d / 2 + 1e-9) {
    std::snprintf(buf, sizeof buf, "dx = %.3g D (> 0.5 D): the wake recovery between rows is resolved coarsely", g.dx() / d);
    warnings.emplace_back(buf);
  }
  double x_min = 1e300, x_max = -1e300, y_min = 1e300, y_max = -1e300;
  for (const auto& t : c.model.turbines)
    x_min = std::min(x_min, t.x), x_max = std::max(x_max, t.x), y_min = std::min(y_min, t.y), y_max = std::max(y_max, t.y);
  if (!rotors.empty()) {
    const double lateral = std::min(y_min, g.length_y() - y_max) / d;
    const double upstream = x_min / d, downstream = (g.length_x() - x_max) / d;
    std::printf("  margins: %.3g D upstream, %.3g D downstream, %.3g D to the nearest lateral edge\n", upstream, downstream,
                lateral);
    if (lateral < 2.0 - 1e-9) {
      std::snprintf(buf, sizeof buf, "a turbine is %.3g D from a lateral edge (< 2 D): the open lateral boundary is close to its wake", lateral);
      warnings.emplace_back(buf);
    }
    if (upstream < 2.0 - 1e-9) {
      std::snprintf(buf, sizeof buf, "the first row is %.3g D from the inflow (< 2 D): its induction reaches the inflow boundary", upstream);
      warnings.emplace_back(buf);
    }
    if (downstream < 3.0 - 1e-9) {
      std::snprintf(buf, sizeof buf, "the last row is %.3g D from the outlet (< 3 D): its wake leaves through the outlet early", downstream);
      warnings.emplace_back(buf);
    }
  }
  for (const auto& w : warnings) std::printf("  warning: %s\n", w.c_str());
  return 0;
}

}  // namespace wflab::cli
