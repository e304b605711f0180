#include "wflab/harness/faults.hpp"

#include <cmath>

namespace wflab::harness {

namespace {
using estimation::FaultKind;
using estimation::FaultSensors;
using estimation::SensorKind;

bool is_probe(const estimation::Sensor& s) { return s.kind == SensorKind::probe_u || s.kind == SensorKind::probe_v; }
}  // namespace

FaultInjector::FaultInjector(std::vector<estimation::Fault> faults, double start_time_s, double dt_s, std::size_t n_turbines)
    : faults_(std::move(faults)), state_(faults_.size()), start_time_s_(start_time_s), dt_s_(dt_s) {
  for (std::size_t i = 0; i < faults_.size(); ++i)
    if (faults_[i].kind == FaultKind::stuck) state_[i].held_power.assign(n_turbines, NAN);
}

void FaultInjector::begin_step(double t_s) {
  const double rel = t_s - start_time_s_, eps = 1e-6 * dt_s_;
  active_count_ = 0;
  onset_ = false;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const auto& f = faults_[i];
    State& st = state_[i];
    const bool was = st.active;
    st.active = rel >= f.from_s - eps && rel < f.to_s - eps;
    if (!st.active) continue;
    ++active_count_;
    ++st.steps;
    if (st.first_t_s < 0) st.first_t_s = t_s;
    st.last_t_s = t_s;
    if (f.kind == FaultKind::stuck && !was) {  // a new onset: read the values again
      onset_ = true;
      st.held_sensor.clear();
      std::fill(st.held_power.begin(), st.held_power.end(), NAN);
    }
  }
}

void FaultInjector::apply_trips(model::TurbineCommands& q) const {
  for (std::size_t i = 0; i < faults_.size(); ++i)
    if (state_[i].active && faults_[i].kind == FaultKind::trip)
      q.ct_prime[static_cast<std::size_t>(faults_[i].turbine - 1)] = 0.0;
}

void FaultInjector::filter_powers(std::span<const double> measured, std::vector<double>& told) {
  told.assign(measured.begin(), measured.end());
  if (last_told_.empty()) last_told_ = told;  // the first call: the powers told before the run
  for (std::size_t i = 0; i < faults_.size(); ++i) {  // stuck first: a drop-out on top of it withholds even that
    const auto& f = faults_[i];
    State& st = state_[i];
    if (!st.active || f.kind != FaultKind::stuck || f.turbine == 0 || f.sensors == FaultSensors::rotor_u) continue;
    const auto t = static_cast<std::size_t>(f.turbine - 1);
    if (std::isnan(st.held_power[t])) st.held_power[t] = measured[t];
    told[t] = st.held_power[t];
  }
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const auto& f = faults_[i];
    if (!state_[i].active || f.kind != FaultKind::dropout || f.turbine == 0 || f.sensors == FaultSensors::rotor_u) continue;
    const auto t = static_cast<std::size_t>(f.turbine - 1);
    told[t] = last_told_[t];
  }
  last_told_ = told;
}

bool FaultInjector::hits(const estimation::Fault& f, const estimation::Sensor& s, int probe) const {
  if (f.kind == FaultKind::trip) return false;
  if (f.probe > 0) return is_probe(s) && probe == f.probe;
  if (is_probe(s) || s.turbine != f.turbine - 1) return false;
  return f.sensors == FaultSensors::all || (f.sensors == FaultSensors::power) == (s.kind == SensorKind::power);
}

void FaultInjector::filter(const std::vector<estimation::Sensor>& sensors, estimation::Observation& y) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const auto& f = faults_[i];
    State& st = state_[i];
    if (!st.active || f.kind == FaultKind::trip) continue;
    if (f.kind == FaultKind::stuck && st.held_sensor.empty()) st.held_sensor.assign(sensors.size(), NAN);
    int probe = 0;
    for (std::size_t r = 0; r < sensors.size(); ++r) {
      if (is_probe(sensors[r])) ++probe;
      if (!hits(f, sensors[r], probe)) continue;
      const auto e = static_cast<Eigen::Index>(r);
      if (f.kind == FaultKind::dropout) {
        if (y.present[r]) ++st.withheld;
        y.present[r] = 0;
      } else {
        if (std::isnan(st.held_sensor[r])) st.held_sensor[r] = y.value[e];
        y.value[e] = st.held_sensor[r];
      }
    }
  }
  // (A stuck fault changes only values: a drop-out on the same sensor keeps it absent.)
}

nlohmann::json FaultInjector::describe() const {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const auto& f = faults_[i];
    const State& st = state_[i];
    nlohmann::json e{{"type", estimation::to_string(f.kind)}, {"from_s", f.from_s}, {"to_s", f.to_s}};
    if (f.turbine > 0) e["turbine"] = f.turbine;
    if (f.probe > 0) e["probe"] = f.probe;
    if (f.kind != FaultKind::trip && f.turbine > 0) e["sensors"] = estimation::to_string(f.sensors);
    e["steps_active"] = st.steps;
    e["t_from_s"] = st.steps > 0 ? nlohmann::json(st.first_t_s) : nlohmann::json();
    e["t_to_s"] = st.steps > 0 ? nlohmann::json(st.last_t_s + dt_s_) : nlohmann::json();
    if (f.kind == FaultKind::dropout) e["measurements_withheld"] = st.withheld;
    list.push_back(std::move(e));
  }
  return list;
}

}  // namespace wflab::harness
