#pragma once
// The parts of the _wflab module, one function per file (python/src/<part>.cpp).
#include <pybind11/pybind11.h>

namespace wflab::py {
void bind_case(pybind11::module_& m);
void bind_simulator(pybind11::module_& m);
void bind_closed_loop(pybind11::module_& m);
void bind_steady(pybind11::module_& m);
}  // namespace wflab::py
