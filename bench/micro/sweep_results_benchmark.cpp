// Google Benchmark of one write of a sweep's results files (sweep::write_results: results.csv,
// results.json, results.md, each atomically) for N rows, half of them done and half "not run":
// /N/1 with the fsyncs (Durability::power_loss, the final write), /N/0 without them
// (process_kill: the rewrites while a sweep runs, docs/sweeps.md).
//   build/bin/sweep_results_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Writes into $TMPDIR (or /tmp)/wflab_sweep_results_benchmark.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wflab/sweep/sweep_runner.hpp"

using namespace wflab;
using nlohmann::json;

namespace {

void BM_WriteSweepResults(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const Durability durability = st.range(1) != 0 ? Durability::power_loss : Durability::process_kill;
  sweep::SweepPlan plan;
  plan.name = "bench";
  plan.file = "bench.yaml";
  plan.fingerprint = "0123456789abcdef";
  plan.dimension_keys = {"inflow.u_ms", "inflow.v_ms", "controller"};
  plan.duration_s = 1;
  std::vector<json> rows;
  for (std::size_t i = 0; i < n; ++i) {
    sweep::ScenarioSpec s;
    s.index = i;
    s.id = "s" + std::to_string(i) + "_greedy_0123abcd";
    s.fingerprint = "0123456789abcdef";
    s.controller_label = "greedy";
    s.values = {{"inflow.u_ms", 6.0 + 0.1 * static_cast<double>(i % 16)}, {"inflow.v_ms", 0.1 * static_cast<double>(i / 16)},
                {"controller", "greedy"}};
    json row = sweep::failed_row(s, "not run: the sweep had not finished this scenario when this file was written");
    if (i % 2 == 0) {  // a done row: every metric column
      row["status"] = "ok";
      row.erase("error");
      for (const char* k : {"gain_pct", "energy_gain_pct", "energy_MWh", "greedy_energy_MWh", "P_last_step_W",
                            "max_abs_yaw_deg", "del_thrust_N", "del_moment_Nm", "greedy_del_thrust_N",
                            "greedy_del_moment_Nm", "yaw_travel_deg", "yaw_duty", "ct_travel", "update_s_median", "R_max"})
        row[k] = 1.2345678901234567 * static_cast<double>(i + 1);
      for (const char* k : {"violations_ct", "violations_yaw", "yaw_reversals"}) row[k] = 0;
      row["wall_s"] = 0.0123456789;
    }
    rows.push_back(row);
  }
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path out = std::filesystem::path(tmp ? tmp : "/tmp") / "wflab_sweep_results_benchmark";
  std::filesystem::create_directories(out);
  for (auto _ : st) sweep::write_results(plan, rows, out, durability);
  std::filesystem::remove_all(out);
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_WriteSweepResults)
    ->ArgsProduct({{16, 256, 1024, 4096}, {0, 1}})
    ->ArgNames({"rows", "fsync"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
