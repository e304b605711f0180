#include "handles.hpp"

#include <random>

#include "mx_convert.hpp"

namespace wflab::mex {

namespace {

struct Table {
  Table() {
    std::random_device rd;
    salt = (static_cast<std::uint64_t>(rd()) & 0x7fffffffULL) | 0x1ULL;  // never 0: id 0 is never valid
  }
  std::uint64_t salt;
  std::uint64_t next = 1;
  std::unordered_map<std::uint64_t, std::unique_ptr<Object>> objects;
};

Table& table() {
  static Table t;
  return t;
}

std::optional<std::uint64_t> id_value(const mxArray* h) {
  if (h == nullptr || !mxIsUint64(h) || mxGetNumberOfElements(h) != 1) return std::nullopt;
  return *static_cast<const std::uint64_t*>(mxGetData(h));
}

// The id of a wflab_handle object (its property `id`) or of a bare uint64 id.
std::optional<std::uint64_t> id_of(const mxArray* h) {
  if (h != nullptr && mxIsClass(h, "wflab_handle") && mxGetNumberOfElements(h) == 1) {
    mxArray* p = mxGetProperty(h, 0, "id");
    const auto id = id_value(p);
    if (p != nullptr) mxDestroyArray(p);
    return id;
  }
  return id_value(h);
}

}  // namespace

Simulator::Simulator(const io::CaseConfig& c)
    : config(c),
      model(std::make_unique<model::WindFarmModel>(c.model, c.solver)),
      state(model->initial_state()),
      commands(model::TurbineCommands::uniform(model->num_turbines(), 2.0, 0.0)) {}

Steady::Steady(const io::CaseConfig& c) : config(c), objective(c.model, c.solver, optim::Objective::power) {}

std::uint64_t add_object(std::unique_ptr<Object> o) {
  Table& t = table();
  const std::uint64_t id = (t.salt << 32) | (t.next++ & 0xffffffffULL);
  t.objects.emplace(id, std::move(o));
  return id;
}

Object& get_any(const mxArray* h, const char* what) {
  const auto id = id_of(h);
  if (!id)
    throw HandleError(std::string(what) + ": not a wflab handle (got " + describe(h) +
                      "); make one with wflab_simulator, wflab_load_state or wflab_steady");
  auto& objects = table().objects;
  const auto it = objects.find(*id);
  if (it == objects.end())
    throw HandleError(std::string(what) +
                      ": the handle is stale (its object was deleted, or the MEX file was cleared since it was made)");
  return *it->second;
}

bool free_object(const mxArray* h) noexcept {
  const auto id = id_of(h);
  return id && table().objects.erase(*id) == 1;
}

std::size_t live_objects() noexcept { return table().objects.size(); }

void free_all_objects() noexcept { table().objects.clear(); }

mxArray* id_array(std::uint64_t id) {
  mxArray* r = mxCreateNumericMatrix(1, 1, mxUINT64_CLASS, mxREAL);
  *static_cast<std::uint64_t*>(mxGetData(r)) = id;
  return r;
}

}  // namespace wflab::mex
