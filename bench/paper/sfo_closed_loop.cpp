// SFO on the paper case from the greedy state (controllers.md §1.3, §4, §5): spin-up 6000 s of
// greedy (gmres), then SFO in closed loop with the perfect estimator, one call per 1-s step, run
// by the harness (timeline of controllers.md §0.1). Prints the metrics of §5 and the transient
// of §1.3 (dip, bound hits, final inputs) and optionally writes the harness's timeseries CSV.
//
//   build/bin/sfo_closed_loop [--duration 10000] [--step-yaw-deg 10] [--relinearize-every 1]
//                             [--solve forward|adjoint] [--adjoint-refactor-every 1]
//                             [--output exact|simplified] [--csv file]
//
// The timed part is Sfo::update() only (the harness's timer, controllers.md §5 "t_k^comp").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <vector>

#include "support/paper_case.hpp"
#include "wflab/control/sfo.hpp"
#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/metrics.hpp"
#include "wflab/model/wind_farm_model.hpp"

using namespace wflab;

namespace {
constexpr double kDeg = 180.0 / 3.14159265358979323846;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  long duration = 10000;
  control::SfoConfig config;
  std::string csv;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    const std::string v = argv[i + 1];
    if (a == "--duration") duration = std::stol(v);
    else if (a == "--step-yaw-deg") config.step_yaw_deg = std::stod(v);
    else if (a == "--step-ct") config.step_ct = std::stod(v);
    else if (a == "--relinearize-every") config.relinearize_every = std::stol(v);
    else if (a == "--adjoint-refactor-every") config.adjoint_refactor_every = std::stol(v);
    else if (a == "--solve") config.sensitivity_solve = v == "adjoint" ? control::SensitivitySolve::adjoint : control::SensitivitySolve::forward;
    else if (a == "--output") config.output_jacobian = v == "simplified" ? model::OutputJacobian::simplified : model::OutputJacobian::exact;
    else if (a == "--csv") csv = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }

  const auto params = test_support::paper_params();
  const auto options = test_support::solver_options(solver::LinearSolverKind::gmres);
  model::WindFarmModel plant(params, options);
  model::FlowState state = plant.initial_state();
  const std::size_t n = params.turbines.size();
  const model::TurbineCommands greedy = model::TurbineCommands::uniform(n, 2.0, 0.0);
  std::vector<double> power;
  double p_prev = 0, p_last = 0;
  for (int k = 0; k < 6000; ++k) {
    power = plant.step(state, greedy).power;
    p_prev = p_last;
    p_last = std::accumulate(power.begin(), power.end(), 0.0);
  }
  const double p_greedy = p_last;
  std::printf("greedy after 6000 s: P = %.6f MW (last-step relative change %.2e)\n", p_greedy / 1e6,
              std::abs(p_last - p_prev) / p_last);

  control::Sfo sfo(config);
  control::ControlSetup setup;
  setup.n_turbines = n;
  setup.initial_commands = greedy;
  setup.model_params = params;
  setup.solver_options = options;
  sfo.reset(setup);

  std::vector<double> j_hist;
  std::vector<char> refreshed;
  long solves = 0, factorizations = 0;
  harness::Estimator estimator("perfect");
  io::TimeseriesRecorder rec(n, harness::extra_columns(sfo));
  const auto record = harness::run_closed_loop(plant, state, sfo, estimator, setup, duration, rec, [&](long, long, const auto&) {
    double sig[3];
    sfo.signals(sig);
    j_hist.push_back(sig[0]);
    const auto stats = sfo.stats();
    refreshed.push_back(stats["relinearized"].get<bool>() ? 1 : 0);
    solves += stats["linear_solves"].get<long>();
    factorizations += stats["factorized"].get<bool>() ? 1 : 0;
  });
  if (!csv.empty()) rec.write_csv(csv);
  const std::vector<double>& p_hist = record.p_total_w;
  const std::vector<double>& t_comp = record.update_s;
  std::vector<double> t_refresh, t_reuse;
  for (std::size_t k = 0; k < t_comp.size(); ++k) (refreshed[k] ? t_refresh : t_reuse).push_back(t_comp[k]);
  const double max_yaw = record.max_abs_yaw_rad * kDeg;
  long first_yaw_bound = -1;
  long ct_at_upper = 0;
  std::vector<long> ct_bound_steps(n, 0);
  for (std::size_t k = 0; k < rec.n_rows(); ++k) {
    const auto row = rec.row(k);
    bool any = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (row[2 + 2 * n + i] >= setup.bounds.ct_max) {
        ++ct_bound_steps[i];
        any = true;
      }
      if (first_yaw_bound < 0 && std::abs(row[2 + 3 * n + i]) >= setup.bounds.yaw_max * kDeg - 1e-9)
        first_yaw_bound = static_cast<long>(k);
    }
    ct_at_upper += any ? 1 : 0;
  }
  const model::TurbineCommands& applied = record.last_commands;
  harness::MetricsOptions mo;
  const auto metrics = harness::compute_metrics(p_hist, t_comp, std::vector<double>(p_hist.size(), p_greedy), mo);
  std::printf("harness metrics: %s\n", metrics.to_json().dump().c_str());

  const long w = std::min<long>(100, duration);
  const double p_final = std::accumulate(p_hist.end() - w, p_hist.end(), 0.0) / static_cast<double>(w);
  const auto dip = std::min_element(p_hist.begin(), p_hist.end());
  long back_at_greedy = -1;
  for (long k = dip - p_hist.begin(); k < duration; ++k)
    if (p_hist[static_cast<std::size_t>(k)] >= p_greedy) {
      back_at_greedy = k;
      break;
    }
  // Settling (controllers.md §5): first k after which |P − P_final| stays within the band.
  auto settle = [&](double band) {
    long ks = 0;
    for (long k = 0; k < duration; ++k)
      if (std::abs(p_hist[static_cast<std::size_t>(k)] - p_final) > band) ks = k + 1;
    return ks;
  };
  long j_rises = 0;
  for (long k = 1; k < duration; ++k) if (j_hist[static_cast<std::size_t>(k)] > j_hist[static_cast<std::size_t>(k - 1)]) j_rises = k;

  std::printf("SFO step_ct %.3g step_yaw_deg %.3g relinearize_every %ld solve %s output %s, %ld s\n", config.step_ct,
              config.step_yaw_deg, config.relinearize_every, std::string(control::to_string(config.sensitivity_solve)).c_str(),
              std::string(control::to_string(config.output_jacobian)).c_str(), duration);
  std::printf("P_final (mean of last %ld s) = %.6f MW, last step %.6f MW, gain over greedy %.2f %% (last step %.2f %%)\n", w,
              p_final / 1e6, p_hist.back() / 1e6, 100 * (p_final - p_greedy) / p_greedy,
              100 * (p_hist.back() - p_greedy) / p_greedy);
  std::printf("J last = %.6f; last step where J rose: k = %ld\n", j_hist.back(), j_rises);
  std::printf("dip: min P = %.6f MW (%.2f %% below greedy) at t = %ld s; back at greedy at t = %ld s\n", *dip / 1e6,
              100 * (p_greedy - *dip) / p_greedy, static_cast<long>(dip - p_hist.begin()), back_at_greedy);
  std::printf("max |yaw| = %.2f deg; first yaw on its bound at k = %ld; steps with some C'_T at 2.5: %ld (", max_yaw,
              first_yaw_bound, ct_at_upper);
  for (std::size_t i = 0; i < n; ++i) std::printf("%sT%zu %ld", i ? ", " : "", i + 1, ct_bound_steps[i]);
  std::printf(")\n");
  std::printf("final C'_T:");
  for (double c : applied.ct_prime) std::printf(" %.3f", c);
  std::printf("\nfinal yaw [deg]:");
  for (double y : applied.yaw) std::printf(" %.2f", y * kDeg);
  std::printf("\n");
  const double gained = std::abs(p_final - p_greedy);
  std::printf("settling k_s: 2 %% band %ld, 5 %% %ld, 1 %% %ld, +-0.5 %% of P_final %ld\n", settle(0.02 * gained),
              settle(0.05 * gained), settle(0.01 * gained), settle(0.005 * p_final));
  const double sum_t = std::accumulate(t_comp.begin(), t_comp.end(), 0.0);
  std::printf("per-update time: mean %.3f ms, median %.3f ms, max %.3f ms; refresh calls median %.3f ms (%zu), reuse calls "
              "median %.4f ms (%zu); total %.2f s, R_final = %.2e\n",
              1e3 * sum_t / static_cast<double>(duration), 1e3 * median(t_comp),
              1e3 * *std::max_element(t_comp.begin(), t_comp.end()), 1e3 * median(t_refresh), t_refresh.size(),
              1e3 * median(t_reuse), t_reuse.size(), sum_t, sum_t / static_cast<double>(duration));
  std::printf("linear solves per call %.2f, factorizations of K %ld\n", static_cast<double>(solves) / static_cast<double>(duration),
              factorizations);
  return 0;
}
