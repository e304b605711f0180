// _wflab: the compiled core of the wflab Python package (STYLE §12: thin bindings over the C++
// API; the pure-Python parts live in python/wflab/).
#include "bindings.hpp"
#include "convert.hpp"
#include "wflab/control/registry.hpp"
#include "wflab/core/build_info.hpp"

PYBIND11_MODULE(_wflab, m) {
  namespace py = pybind11;
  m.doc() = "wflab's compiled core: cases, the plant, the closed loop, the steady state";
  const wflab::BuildInfo b = wflab::build_info();
  m.attr("__version__") = b.version;
  m.attr("git_commit") = b.git_commit;
  m.attr("build_type") = b.build_type;
  m.def("controller_names", &wflab::control::controller_names, "Every registered controller name.");
  wflab::py::register_errors(m);
  wflab::py::bind_case(m);
  wflab::py::bind_simulator(m);
  wflab::py::bind_closed_loop(m);
  wflab::py::bind_steady(m);
}
