// wflab.Case: a validated case (io::CaseConfig), from a YAML file or a dict, with the CLI's rules.
#include <pybind11/stl.h>

#include <functional>
#include <string>

#include "bindings.hpp"
#include "convert.hpp"
#include "wflab/io/case_config.hpp"
#include "wflab/io/case_json.hpp"

namespace wflab::py {

void bind_case(py::module_& m) {
  using io::CaseConfig;
  py::class_<CaseConfig>(m, "Case", R"(A simulation case: domain, inflow, turbines, solver (the YAML schema of
cases/paper_3x3.yaml). Validated strictly, as by the CLI: any problem raises wflab.ConfigError
naming the key path, the value and what is allowed, and no Case is made.)")
      .def_static("from_yaml", &io::load_case_file, py::arg("path"),
                  "Reads and validates a case file (YAML). Raises wflab.ConfigError.")
      .def_static(
          "from_dict",
          [](py::handle d, const std::string& source) {
            if (!py::isinstance<py::dict>(d))
              throw ConfigError("case", py::repr(d).cast<std::string>(), "a dict in the layout of a case file");
            // JSON is YAML: the dict goes through the very parser and checks of a case file.
            return io::parse_case_yaml(to_json(d, "").dump(1), source);
          },
          py::arg("d"), py::arg("source") = "dict",
          "A case from a dict with the keys of a case file (nested: {'domain': {'nx': 50, ...}}). `source` names it in "
          "messages and is the default name. Raises wflab.ConfigError.")
      .def("to_dict", [](const CaseConfig& c) { return from_json(io::case_to_json(c)); },
           "Every key, defaults filled in; Case.from_dict(c.to_dict()) == c.")
      .def("to_yaml", &io::case_to_yaml, "The case as a complete YAML document.")
      .def_property_readonly("name", [](const CaseConfig& c) { return c.name; })
      .def_property_readonly("nx", [](const CaseConfig& c) { return c.model.nx; }, "Grid lines in x (Nx).")
      .def_property_readonly("ny", [](const CaseConfig& c) { return c.model.ny; }, "Grid lines in y (Ny).")
      .def_property_readonly("dt_s", [](const CaseConfig& c) { return c.model.dt; }, "Plant time step [s].")
      .def_property_readonly("length_x_m", [](const CaseConfig& c) { return c.model.length_x; })
      .def_property_readonly("length_y_m", [](const CaseConfig& c) { return c.model.length_y; })
      .def_property_readonly("u_inf_ms", [](const CaseConfig& c) { return c.model.u_inf; }, "Inflow u [m/s].")
      .def_property_readonly("rotor_diameter_m", [](const CaseConfig& c) { return c.model.rotor_diameter; })
      .def_property_readonly("n_turbines", [](const CaseConfig& c) { return c.model.turbines.size(); })
      .def_property_readonly(
          "turbines",
          [](const CaseConfig& c) {
            std::vector<std::pair<double, double>> xy;
            for (const auto& t : c.model.turbines) xy.emplace_back(t.x, t.y);
            return xy;
          },
          "Rotor centres [(x_m, y_m), ...] in turbine order.")
      .def_property_readonly(
          "turbine_diameters_m",
          [](const CaseConfig& c) {
            std::vector<double> d;
            for (std::size_t t = 0; t < c.model.turbines.size(); ++t) d.push_back(c.model.diameter_of(t));
            return d;
          },
          "Each turbine's rotor diameter [m] (its own farm.turbines[i].diameter_m, or the case's).")
      .def("__eq__", [](const CaseConfig& a, const CaseConfig& b) { return a == b; })
      // Equal cases have equal YAML documents (every key, defaults filled in), so equal hashes.
      .def("__hash__", [](const CaseConfig& c) { return std::hash<std::string>{}(io::case_to_yaml(c)); })
      .def("__repr__", [](const CaseConfig& c) {
        return "<wflab.Case '" + c.name + "': " + std::to_string(c.model.nx) + " x " + std::to_string(c.model.ny) +
               " grid, " + std::to_string(c.model.turbines.size()) + " turbines>";
      });
}

}  // namespace wflab::py
