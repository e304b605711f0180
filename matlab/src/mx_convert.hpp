#pragma once
// Conversions between MATLAB/Octave arrays (the MEX API, mex.h) and wflab's C++ types. Every
// array handed back is a new mxArray holding a copy (STYLE §12: nothing aliases a C++ buffer).
#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "mex.h"
#include "wflab/io/output.hpp"

namespace wflab::mex {

/// A struct (object), struct array or cell (list), char row (string), logical or real double
/// (scalar: a number, whole values as integers; vector: a list; matrix: a list of rows), or a
/// scalar of another real numeric class (int32, single, ...), as JSON.
/// @throws wflab::ConfigError naming `key` for anything else (complex, int types, objects, ...).
nlohmann::json to_json(const mxArray* a, const std::string& key);
/// JSON as arrays: objects -> 1x1 structs, lists of numbers -> 1xn double, other lists -> 1xn
/// cells, strings -> char, bools -> logical, null -> []. Keys that are not MATLAB names are made
/// ones (invalid characters -> '_').
mxArray* from_json(const nlohmann::json& j);

/// The text of a char row. @throws ConfigError naming `key` if `a` is not one.
std::string get_string(const mxArray* a, const std::string& key);
/// A real, finite-or-not numeric or logical scalar. @throws ConfigError naming `key` otherwise.
double get_scalar(const mxArray* a, const std::string& key);
/// One value per turbine from a scalar (every turbine) or a real double vector of n, times
/// `scale`, into `out` (resized to n). @throws ConfigError naming `key` for a wrong size or type.
void per_turbine(const mxArray* a, std::size_t n, const std::string& key, double scale, std::vector<double>& out);

/// A short description of an argument for messages ("1x3 double", "'abc'", "2.5").
std::string describe(const mxArray* a);

/// A new n x 1 double column holding a copy of v.
mxArray* column(std::span<const double> v);
/// A new real double scalar.
mxArray* scalar(double v);
/// A new nx x ny double matrix, element (i, j) = field[i * ny + j] (the row-major field order of
/// model::Grid: x along the first index, as WFSim's sol.u).
mxArray* field_matrix(std::span<const double> field, int nx, int ny);
/// A 1x1 struct of the timeseries columns (timeseries.csv's header names), each rows x 1.
mxArray* timeseries_struct(const io::TimeseriesRecorder& rec);

}  // namespace wflab::mex
