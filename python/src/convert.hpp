#pragma once
// Conversions between Python and wflab's C++ types, and the exception translation (STYLE §12:
// ConfigError -> wflab.ConfigError (a ValueError), NumericalError -> wflab.NumericalError).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "wflab/io/output.hpp"

namespace wflab::py {

namespace py = pybind11;

/// A Python object of dicts, lists, numbers, bools, strings and None (numpy scalars and arrays
/// too) as JSON. @throws wflab::ConfigError naming `key` for anything else.
nlohmann::json to_json(py::handle h, const std::string& key);
/// JSON as Python dicts, lists, floats, ints, bools, strings and None.
py::object from_json(const nlohmann::json& j);

/// One value per turbine from a number (every turbine) or a sequence of n numbers, times `scale`.
/// @throws wflab::ConfigError naming `key` for a wrong length or a non-number.
void per_turbine(py::handle h, std::size_t n, const std::string& key, double scale, std::vector<double>& out);

/// A new 1-D numpy array holding a copy of `v`.
py::array_t<double> copy_array(std::span<const double> v);

/// The columns of a run's timeseries (the timeseries.csv header) as a dict of new numpy arrays.
py::dict timeseries_columns(const io::TimeseriesRecorder& rec);

/// Registers the translators for wflab's C++ exceptions.
void register_errors(py::module_& m);

}  // namespace wflab::py
