#include "wflab/io/case_json.hpp"

#include <string>

#include "wflab/io/case_schema.hpp"

namespace wflab::io {

namespace {
struct JsonValue {
  const CaseConfig& c;
  nlohmann::json operator()(double model::ModelParams::*p) const { return c.model.*p; }
  nlohmann::json operator()(int model::ModelParams::*p) const { return c.model.*p; }
  nlohmann::json operator()(bool model::ModelParams::*p) const { return c.model.*p; }
  nlohmann::json operator()(double solver::SolverOptions::*p) const { return c.solver.*p; }
  nlohmann::json operator()(int solver::SolverOptions::*p) const { return c.solver.*p; }
  template <detail::NamedEnum E>
  nlohmann::json operator()(E solver::SolverOptions::*p) const {
    return std::string(to_string(c.solver.*p));
  }
};
}  // namespace

nlohmann::json case_to_json(const CaseConfig& config) {
  nlohmann::json j;
  j["name"] = config.name;
  for (const auto& f : detail::case_fields()) {
    j[std::string(f.section)][std::string(f.key)] = std::visit(JsonValue{config}, f.member);
  }
  if (!config.model.inflow_schedule.empty()) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : config.model.inflow_schedule.points) pts.push_back({{"t_s", p.t_s}, {"u_ms", p.u}, {"v_ms", p.v}});
    j["inflow"]["schedule"] = std::move(pts);
  }
  nlohmann::json turbines = nlohmann::json::array();
  for (const auto& t : config.model.turbines) {
    nlohmann::json e = {{"x_m", t.x}, {"y_m", t.y}};
    if (t.diameter) e["diameter_m"] = *t.diameter;
    if (t.force_scale) e["force_scale"] = *t.force_scale;
    if (t.power_scale) e["power_scale"] = *t.power_scale;
    if (t.hub_height) e["hub_height_m"] = *t.hub_height;
    turbines.push_back(std::move(e));
  }
  j["farm"]["turbines"] = std::move(turbines);
  return j;
}

}  // namespace wflab::io
