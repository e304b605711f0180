#include "convert.hpp"

#include <cmath>

#include "wflab/core/error.hpp"

namespace wflab::py {

nlohmann::json to_json(py::handle h, const std::string& key) {
  if (h.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(h)) return h.cast<bool>();
  if (py::isinstance<py::int_>(h)) return h.cast<long long>();
  if (py::isinstance<py::float_>(h)) return h.cast<double>();
  if (py::isinstance<py::str>(h)) return h.cast<std::string>();
  if (py::isinstance<py::dict>(h)) {
    nlohmann::json o = nlohmann::json::object();
    for (auto item : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw ConfigError(key, py::repr(item.first).cast<std::string>(), "string keys only");
      const auto k = item.first.cast<std::string>();
      o[k] = to_json(item.second, key.empty() ? k : key + "." + k);
    }
    return o;
  }
  if (py::isinstance<py::array>(h)) return to_json(h.attr("tolist")(), key);
  if (py::hasattr(h, "dtype") && py::hasattr(h, "item")) return to_json(h.attr("item")(), key);  // numpy scalar
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    nlohmann::json a = nlohmann::json::array();
    std::size_t i = 0;
    for (auto item : h) a.push_back(to_json(item, key + "[" + std::to_string(i++) + "]"));
    return a;
  }
  throw ConfigError(key, py::repr(h).cast<std::string>(), "a dict, list, number, bool or string");
}

py::object from_json(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(from_json(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = from_json(it.value());
      return d;
    }
    default: return py::none();
  }
}

void per_turbine(py::handle h, std::size_t n, const std::string& key, double scale, std::vector<double>& out) {
  out.resize(n);
  if (PyFloat_Check(h.ptr()) || PyLong_Check(h.ptr())) {  // the fast path: one number for every turbine
    const double v = PyFloat_AsDouble(h.ptr()) * scale;
    for (auto& o : out) o = v;
    return;
  }
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() > 1) {
    PyErr_Clear();
    throw ConfigError(key, py::repr(h).cast<std::string>(),
                      "a number or a sequence of " + std::to_string(n) + " numbers (one per turbine)");
  }
  const auto size = static_cast<std::size_t>(a.size());
  if (size != 1 && size != n)
    throw ConfigError(key, py::repr(h).cast<std::string>(),
                      "a number or a sequence of exactly " + std::to_string(n) + " numbers (got " + std::to_string(size) + ")");
  const double* d = a.data();
  for (std::size_t t = 0; t < n; ++t) out[t] = d[size == 1 ? 0 : t] * scale;
}

py::array_t<double> copy_array(std::span<const double> v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict timeseries_columns(const io::TimeseriesRecorder& rec) {
  const auto names = rec.column_names();
  const std::size_t rows = rec.n_rows();
  std::vector<py::array_t<double>> cols;
  for (std::size_t c = 0; c < names.size(); ++c) cols.emplace_back(static_cast<py::ssize_t>(rows));
  for (std::size_t r = 0; r < rows; ++r) {
    const auto row = rec.row(r);
    for (std::size_t c = 0; c < names.size(); ++c) cols[c].mutable_data()[r] = row[c];
  }
  py::dict d;
  for (std::size_t c = 0; c < names.size(); ++c) d[py::str(names[c])] = cols[c];
  return d;
}

void register_errors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      py::object cls = py::module_::import("wflab.errors").attr("ConfigError");
      py::list issues;
      for (const auto& i : e.issues()) {
        py::dict d;
        d["key"] = i.key;
        d["value"] = i.value;
        d["allowed"] = i.allowed;
        issues.append(d);
      }
      py::object inst = cls(py::str(e.what()), issues);
      PyErr_SetObject(cls.ptr(), inst.ptr());
    } catch (const IoError& e) {
      py::object cls = py::module_::import("wflab.errors").attr("IoError");
      py::object inst = cls(py::str(e.what()), e.path(), e.reason());
      PyErr_SetObject(cls.ptr(), inst.ptr());
    } catch (const NumericalError& e) {
      py::object cls = py::module_::import("wflab.errors").attr("NumericalError");
      py::object inst = cls(py::str(e.what()), e.step(), e.time_s(), e.where(), e.detail());
      PyErr_SetObject(cls.ptr(), inst.ptr());
    }
  });
}

}  // namespace wflab::py
