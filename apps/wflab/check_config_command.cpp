#include <cstdio>

#include "commands.hpp"
#include "wflab/core/error.hpp"
#include "wflab/io/case_config.hpp"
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
              c.model.rotor_diameter, std::string(model::to_string(c.solver.linear_solver)).c_str());
  const auto rotors = model::locate_rotors(g, c.model);
  for (std::size_t t = 0; t < rotors.size(); ++t) {
    std::printf("  T%zu at (%g, %g) m: column %d, rotor rows %d..%d\n", t + 1, c.model.turbines[t].x,
                c.model.turbines[t].y, rotors[t].column, rotors[t].j_lo, rotors[t].j_hi);
  }
  return 0;
}

}  // namespace wflab::cli
