#include "mx_convert.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

#include "wflab/core/error.hpp"

namespace wflab::mex {

namespace {

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

nlohmann::json number_json(double v) {
  // MATLAB has only doubles: a whole value is written as an integer so that integer keys
  // (domain.nx) parse; a real key reads "50" as 50.0 all the same.
  if (std::isfinite(v) && v == std::trunc(v) && std::abs(v) < 9007199254740992.0) return static_cast<long long>(v);
  return v;
}

// A field name MATLAB accepts: letters, digits, '_', starting with a letter, at most 63 chars.
std::string field_name(const std::string& key) {
  std::string s;
  for (char c : key) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) s = "x" + s;
  if (s.size() > 63) s.resize(63);
  return s;
}

mxArray* struct_of(const std::vector<std::string>& names, const std::vector<mxArray*>& values) {
  std::vector<const char*> ptrs;
  for (const auto& n : names) ptrs.push_back(n.c_str());
  mxArray* s = mxCreateStructMatrix(1, 1, static_cast<int>(ptrs.size()), ptrs.data());
  for (std::size_t k = 0; k < values.size(); ++k) mxSetFieldByNumber(s, 0, static_cast<int>(k), values[k]);
  return s;
}

}  // namespace

std::string describe(const mxArray* a) {
  if (a == nullptr) return "(missing)";
  if (mxIsChar(a)) {
    char* c = mxArrayToString(a);
    std::string s = "(char)";
    if (c != nullptr) {
      s.assign(1, '\'');
      s.append(c).push_back('\'');
    }
    mxFree(c);
    return s;
  }
  if ((mxIsDouble(a) || mxIsLogical(a)) && !mxIsComplex(a) && mxGetNumberOfElements(a) == 1) {
    if (mxIsLogical(a)) return mxIsLogicalScalarTrue(a) ? "true" : "false";
    return number_text(mxGetScalar(a));
  }
  return std::to_string(mxGetM(a)) + "x" + std::to_string(mxGetN(a)) + " " + mxGetClassName(a);
}

nlohmann::json to_json(const mxArray* a, const std::string& key) {
  const std::string at = key.empty() ? "case" : key;
  if (mxIsStruct(a)) {
    const std::size_t n = mxGetNumberOfElements(a);
    const int nf = mxGetNumberOfFields(a);
    auto object = [&](std::size_t e, const std::string& k) {
      nlohmann::json o = nlohmann::json::object();
      for (int f = 0; f < nf; ++f) {
        const std::string name = mxGetFieldNameByNumber(a, f);
        const mxArray* v = mxGetFieldByNumber(a, e, f);
        o[name] = v == nullptr ? nlohmann::json::array() : to_json(v, k.empty() ? name : k + "." + name);
      }
      return o;
    };
    if (n == 1) return object(0, key);
    nlohmann::json l = nlohmann::json::array();
    for (std::size_t e = 0; e < n; ++e) l.push_back(object(e, at + "[" + std::to_string(e) + "]"));
    return l;
  }
  if (mxIsCell(a)) {
    nlohmann::json l = nlohmann::json::array();
    for (std::size_t e = 0; e < mxGetNumberOfElements(a); ++e) {
      const mxArray* v = mxGetCell(a, e);
      l.push_back(v == nullptr ? nlohmann::json::array() : to_json(v, at + "[" + std::to_string(e) + "]"));
    }
    return l;
  }
  if (mxIsChar(a)) return get_string(a, at);
  if (mxIsLogical(a) && mxGetNumberOfElements(a) == 1) return mxIsLogicalScalarTrue(a);
  // int32(50), single(8): one number of another numeric class reads as that number.
  if (mxIsNumeric(a) && !mxIsDouble(a) && !mxIsComplex(a) && mxGetNumberOfElements(a) == 1) return number_json(mxGetScalar(a));
  if (mxIsDouble(a) && !mxIsComplex(a) && !mxIsSparse(a)) {
    const double* d = mxGetPr(a);
    const std::size_t m = mxGetM(a), n = mxGetN(a);
    if (mxGetNumberOfDimensions(a) > 2)
      throw ConfigError(at, describe(a), "a number, a vector or a matrix (at most 2 dimensions)");
    if (m * n == 1) return number_json(d[0]);
    nlohmann::json l = nlohmann::json::array();
    if (m == 1 || n == 1) {
      for (std::size_t e = 0; e < m * n; ++e) l.push_back(number_json(d[e]));
      return l;
    }
    for (std::size_t i = 0; i < m; ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (std::size_t j = 0; j < n; ++j) row.push_back(number_json(d[i + j * m]));
      l.push_back(row);
    }
    return l;
  }
  throw ConfigError(at, describe(a), "a struct, cell, char row, logical scalar or real double array");
}

mxArray* from_json(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::boolean: return mxCreateLogicalScalar(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float: return scalar(j.get<double>());
    case nlohmann::json::value_t::string: return mxCreateString(j.get<std::string>().c_str());
    case nlohmann::json::value_t::array: {
      bool numbers = true;
      for (const auto& e : j) numbers = numbers && e.is_number();
      if (numbers) {
        mxArray* r = mxCreateDoubleMatrix(j.empty() ? 0 : 1, j.size(), mxREAL);
        double* d = mxGetPr(r);
        for (std::size_t k = 0; k < j.size(); ++k) d[k] = j[k].get<double>();
        return r;
      }
      mxArray* c = mxCreateCellMatrix(1, j.size());
      for (std::size_t k = 0; k < j.size(); ++k) mxSetCell(c, k, from_json(j[k]));
      return c;
    }
    case nlohmann::json::value_t::object: {
      std::vector<std::string> names;
      std::vector<mxArray*> values;
      for (auto it = j.begin(); it != j.end(); ++it) {
        names.push_back(field_name(it.key()));
        values.push_back(from_json(it.value()));
      }
      return struct_of(names, values);
    }
    default: return mxCreateDoubleMatrix(0, 0, mxREAL);
  }
}

std::string get_string(const mxArray* a, const std::string& key) {
  if (a == nullptr || !mxIsChar(a) || mxGetM(a) > 1) throw ConfigError(key, describe(a), "a text (char row)");
  char* c = mxArrayToString(a);
  if (c == nullptr) throw ConfigError(key, describe(a), "a text (char row)");
  std::string s(c);
  mxFree(c);
  return s;
}

double get_scalar(const mxArray* a, const std::string& key) {
  if (a == nullptr || !(mxIsNumeric(a) || mxIsLogical(a)) || mxIsComplex(a) || mxGetNumberOfElements(a) != 1)
    throw ConfigError(key, describe(a), "a real number");
  return mxGetScalar(a);
}

void per_turbine(const mxArray* a, std::size_t n, const std::string& key, double scale, std::vector<double>& out) {
  out.resize(n);
  const std::string allowed = "a number or a vector of " + std::to_string(n) + " numbers (one per turbine)";
  if (a == nullptr || !mxIsDouble(a) || mxIsComplex(a) || mxIsSparse(a)) {
    if (a != nullptr && (mxIsNumeric(a) || mxIsLogical(a)) && !mxIsComplex(a) && mxGetNumberOfElements(a) == 1) {
      const double v = mxGetScalar(a) * scale;
      for (auto& o : out) o = v;
      return;
    }
    throw ConfigError(key, describe(a), allowed);
  }
  const std::size_t size = mxGetNumberOfElements(a);
  if ((size != 1 && size != n) || (mxGetM(a) != 1 && mxGetN(a) != 1))
    throw ConfigError(key, describe(a), allowed);
  const double* d = mxGetPr(a);
  for (std::size_t t = 0; t < n; ++t) out[t] = d[size == 1 ? 0 : t] * scale;
}

mxArray* column(std::span<const double> v) {
  mxArray* r = mxCreateDoubleMatrix(v.size(), 1, mxREAL);
  if (!v.empty()) std::memcpy(mxGetPr(r), v.data(), v.size() * sizeof(double));
  return r;
}

mxArray* scalar(double v) {
  mxArray* r = mxCreateDoubleMatrix(1, 1, mxREAL);
  *mxGetPr(r) = v;
  return r;
}

mxArray* field_matrix(std::span<const double> field, int nx, int ny) {
  mxArray* r = mxCreateDoubleMatrix(static_cast<std::size_t>(nx), static_cast<std::size_t>(ny), mxREAL);
  double* d = mxGetPr(r);
  const auto ux = static_cast<std::size_t>(nx), uy = static_cast<std::size_t>(ny);
  for (std::size_t i = 0; i < ux; ++i)
    for (std::size_t j = 0; j < uy; ++j) d[i + j * ux] = field[i * uy + j];
  return r;
}

mxArray* timeseries_struct(const io::TimeseriesRecorder& rec) {
  const auto names = rec.column_names();
  const std::size_t rows = rec.n_rows();
  std::vector<mxArray*> cols;
  std::vector<std::string> fields;
  for (const auto& n : names) {
    cols.push_back(mxCreateDoubleMatrix(rows, 1, mxREAL));
    fields.push_back(field_name(n));
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const auto row = rec.row(r);
    for (std::size_t c = 0; c < names.size(); ++c) mxGetPr(cols[c])[r] = row[c];
  }
  return struct_of(fields, cols);
}

}  // namespace wflab::mex
