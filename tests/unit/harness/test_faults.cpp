// Faults of a run (issue 23 item 5): a trip holds the plant's C'_T at 0, a drop-out makes the
// sensors absent for the estimator and holds the controller's last power, a stuck sensor repeats
// its onset value. Each is checked against what the plant itself did (its own recorded columns),
// or against a run built without the faulty sensor, not against the injector's own bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "wflab/harness/closed_loop.hpp"
#include "wflab/harness/faults.hpp"
#include "wflab/harness/run.hpp"
#include "wflab/io/fault_config.hpp"
#include "../../support/control_setup.hpp"
#include "../../support/small_cases.hpp"
#include "../../support/timeseries_column.hpp"

using namespace wflab;
using estimation::Fault;
using estimation::FaultKind;
using estimation::FaultSensors;

namespace {

// Asks for C'_T 1.5 and yaw 0 on every turbine; records the powers and applied C'_T it was told.
class Recorder final : public control::Controller {
 public:
  std::vector<std::vector<double>> seen_power, seen_ct;
  std::string_view name() const override { return "recorder"; }
  void reset(const control::ControlSetup&) override {}
  model::TurbineCommands update(const control::Measurements& m) override {
    seen_power.emplace_back(m.power_w.begin(), m.power_w.end());
    seen_ct.emplace_back(m.applied->ct_prime.begin(), m.applied->ct_prime.end());
    return model::TurbineCommands::uniform(m.power_w.size(), 1.5, 0.0);
  }
  nlohmann::json config_json() const override { return {}; }
};

Fault fault(FaultKind k, int turbine, double from, double to, FaultSensors s = FaultSensors::all) {
  Fault f;
  f.kind = k, f.turbine = turbine, f.from_s = from, f.to_s = to, f.sensors = s;
  return f;
}

struct FaultRun {
  harness::ClosedLoopRecord rec;
  io::TimeseriesRecorder ts{2};
  Recorder c;
};

FaultRun run_with(const harness::Perturbations& perturb, long steps = 30) {
  const auto p = test_support::small_two_turbine_case();
  model::WindFarmModel plant(p, {});
  auto state = plant.initial_state();
  harness::Estimator est("perfect");
  FaultRun r;
  r.ts = io::TimeseriesRecorder(2, harness::extra_columns(r.c, 2, perturb));
  const auto setup = test_support::greedy_setup_for(p);
  r.rec = harness::run_closed_loop(plant, state, r.c, est, setup, steps, r.ts, {}, {}, perturb);
  return r;
}

using test_support::column;
}  // namespace

TEST(Faults, ATripHoldsThePlantsCtAtZeroForItsIntervalOnlyAndTheControllerIsToldSo) {
  const double dt = test_support::small_two_turbine_case().dt;
  harness::Perturbations p;
  p.faults = {fault(FaultKind::trip, 2, 5 * dt, 12 * dt)};
  const FaultRun r = run_with(p);
  const auto ct2 = column(r.ts, "CT_2"), ct1 = column(r.ts, "CT_1"), p2 = column(r.ts, "P_2_W");
  const auto active = column(r.ts, "faults_active");
  for (std::size_t k = 0; k < ct2.size(); ++k) {
    const bool tripped = k >= 5 && k < 12;  // row k: the step that starts at k dt
    EXPECT_EQ(ct2[k], tripped ? 0.0 : 1.5) << k;
    EXPECT_EQ(ct1[k], 1.5) << k;
    EXPECT_EQ(active[k], tripped ? 1.0 : 0.0) << k;
    if (tripped) {
      EXPECT_EQ(p2[k], 0.0) << k;  // the plant's own power of a rotor with no force
    } else if (k > 0) {
      EXPECT_GT(p2[k], 0.0) << k;
    }
  }
  // The controller is told the applied inputs: C'_T 0 while the turbine is down.
  for (std::size_t k = 1; k < r.c.seen_ct.size(); ++k) EXPECT_EQ(r.c.seen_ct[k][1], (k - 1 >= 5 && k - 1 < 12) ? 0.0 : 1.5) << k;
  ASSERT_TRUE(r.rec.faults.is_array());
  EXPECT_EQ(r.rec.faults[0]["type"], "trip");
  EXPECT_EQ(r.rec.faults[0]["steps_active"], 7);
  EXPECT_DOUBLE_EQ(r.rec.faults[0]["t_from_s"].get<double>(), 5 * dt);
  EXPECT_DOUBLE_EQ(r.rec.faults[0]["t_to_s"].get<double>(), 12 * dt);
}

TEST(Faults, WithoutFaultsARunIsBitIdenticalAndHasNoFaultColumn) {
  const FaultRun a = run_with({});
  harness::Perturbations far;  // a fault that never becomes active changes nothing the plant does
  far.faults = {fault(FaultKind::trip, 1, 1e6, 2e6)};
  const FaultRun b = run_with(far);
  const auto names = a.ts.column_names();
  EXPECT_EQ(std::find(names.begin(), names.end(), "faults_active"), names.end());
  EXPECT_EQ(a.rec.p_total_w, b.rec.p_total_w);
  EXPECT_EQ(a.c.seen_power, b.c.seen_power);
  EXPECT_EQ(b.rec.faults[0]["steps_active"], 0);
  EXPECT_TRUE(b.rec.faults[0]["t_from_s"].is_null());
}

TEST(Faults, APowerDropoutHoldsTheLastPowerToldAndAStuckSensorItsOnsetReading) {
  const double dt = test_support::small_two_turbine_case().dt;
  harness::Perturbations p;
  p.faults = {fault(FaultKind::dropout, 1, 4 * dt, 9 * dt), fault(FaultKind::stuck, 2, 6 * dt, 15 * dt)};
  const FaultRun faulty = run_with(p);
  const FaultRun clean = run_with({});
  EXPECT_EQ(faulty.rec.p_total_w, clean.rec.p_total_w);  // sensor faults never touch the plant
  // Call k is told the powers of step k-1 (row k-1 of the plant's own P_i_W columns).
  const auto p1 = column(clean.ts, "P_1_W"), p2 = column(clean.ts, "P_2_W");
  for (std::size_t k = 1; k < faulty.c.seen_power.size(); ++k) {
    const std::size_t row = k - 1;
    const auto& told = faulty.c.seen_power[k];
    EXPECT_TRUE(std::isfinite(told[0]) && std::isfinite(told[1])) << k;
    EXPECT_EQ(told[0], row >= 4 && row < 9 ? p1[3] : p1[row]) << k;   // held at the last reading before it
    EXPECT_EQ(told[1], row >= 6 && row < 15 ? p2[6] : p2[row]) << k;  // repeats its reading at the onset
  }
}

TEST(Faults, TheInjectorWithholdsExactlyTheSensorsOfTheFaultyTurbineOrProbe) {
  std::vector<estimation::Sensor> sensors(6);
  sensors[0].kind = estimation::SensorKind::power, sensors[0].turbine = 0;
  sensors[1].kind = estimation::SensorKind::power, sensors[1].turbine = 1;
  sensors[2].kind = estimation::SensorKind::rotor_u, sensors[2].turbine = 0;
  sensors[3].kind = estimation::SensorKind::rotor_u, sensors[3].turbine = 1;
  sensors[4].kind = estimation::SensorKind::probe_u;
  sensors[5].kind = estimation::SensorKind::probe_v;
  Fault probe2 = fault(FaultKind::dropout, 0, 0, 10);
  probe2.probe = 2;
  harness::FaultInjector inj({fault(FaultKind::dropout, 2, 0, 10, FaultSensors::rotor_u), probe2,
                              fault(FaultKind::stuck, 1, 0, 10, FaultSensors::power)},
                             0.0, 1.0, 2);
  estimation::Observation y;
  y.value = Eigen::VectorXd::LinSpaced(6, 1.0, 6.0);
  y.present.assign(6, 1);
  inj.begin_step(0.0);
  inj.filter(sensors, y);
  EXPECT_EQ(y.present, (std::vector<char>{1, 1, 1, 0, 1, 0}));
  EXPECT_EQ(y.value[0], 1.0);
  y.value = Eigen::VectorXd::LinSpaced(6, 11.0, 16.0);
  y.present.assign(6, 1);
  inj.begin_step(1.0);
  inj.filter(sensors, y);
  EXPECT_EQ(y.value[0], 1.0);   // stuck at its onset reading
  EXPECT_EQ(y.value[1], 12.0);  // the others read on
  inj.begin_step(10.0);          // every fault over (to_s is exclusive)
  EXPECT_EQ(inj.active_count(), 0);
  y.present.assign(6, 1);
  inj.filter(sensors, y);
  EXPECT_EQ(y.present, (std::vector<char>(6, 1)));
}

TEST(Faults, BadFaultsAreRefusedNamingKeyValueAndWhatIsAllowed) {
  const auto issues_of = [](const std::string& json) {
    std::vector<ConfigIssue> issues;
    (void)io::read_faults(nlohmann::ordered_json::parse(json), "f.yaml", "faults", issues);
    std::string all;
    for (const auto& i : issues) all += i.key + " = " + i.value + ": " + i.allowed + "\n";
    return all;
  };
  EXPECT_NE(issues_of(R"([{"type": "trp", "turbine": 1, "from_s": 0, "to_s": 5}])").find("did you mean 'trip'"), std::string::npos);
  EXPECT_NE(issues_of(R"([{"type": "trip", "from_s": 0, "to_s": 5}])").find("faults[0].turbine"), std::string::npos);
  EXPECT_NE(issues_of(R"([{"type": "dropout", "turbine": 1, "from_s": 5, "to_s": 5}])").find("faults[0].to_s = 5"), std::string::npos);
  EXPECT_NE(issues_of(R"([{"type": "dropout", "turbine": 1, "probe": 1, "from_s": 0, "to_s": 5}])").find("one of turbine"),
            std::string::npos);
  EXPECT_NE(issues_of(R"([{"type": "stuck", "turbine": 1, "sensor": "speed", "from_s": 0, "to_s": 5}])").find("faults[0].sensor"),
            std::string::npos);
  EXPECT_NE(issues_of(R"([{"type": "trip", "turbine": 1, "form_s": 0, "to_s": 5}])").find("did you mean 'from_s'"), std::string::npos);
  EXPECT_EQ(issues_of(R"([{"type": "trip", "turbine": 1, "from_s": 0, "to_s": 5}])"), "");
  const auto c = io::check_faults({fault(FaultKind::trip, 3, 0, 5), fault(FaultKind::trip, 1, 0.5, 5)}, 2, 0, 1.0, "f.yaml");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].key, "f.yaml: faults[0].turbine");
  EXPECT_NE(c[0].allowed.find("1..2"), std::string::npos);
  EXPECT_EQ(c[1].key, "f.yaml: faults[1].from_s");
}
