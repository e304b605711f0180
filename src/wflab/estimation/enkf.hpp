#pragma once
/// @file `enkf` (estimation.md §3–§4): the stochastic ensemble Kalman filter of WFObs
/// (WFObs_o_enkf.m, filterSet_WES2018) on the controller's model, with covariance localisation
/// (Gaspari–Cohn), multiplicative inflation and the inflow (speed and direction) estimated in the
/// augmented state. Members step on `threads` threads, each with its own model instance; every
/// random number is keyed by (seed, member, step, purpose), so results do not depend on threads.
#include <cstdint>
#include <memory>
#include <vector>

#include "wflab/estimation/flow_estimator.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::model {
class WindFarmModel;
}

namespace wflab::estimation {

/// Settings of `enkf`, with their defaults. Variances as WFObs gives them (filterSet_WES2018),
/// read as variances [m²/s²] (estimation.md §3 PROPOSAL); the inflow's are wflab's own (WFObs
/// estimates the inflow by a low-pass filter outside the ensemble): docs/estimation.md says why.
struct EnkfSettings {
  int members = 50;                    ///< N (WFObs nrens)
  double inflation = 1.025;            ///< r (WFObs r_infl): the forecast's covariance × r (anomalies × √r) before each analysis; 1 = none
  double localization_m = 131.0;       ///< Gaspari–Cohn length c [m] (WFObs l_locl), support 2c; 0 = off
  double process_noise_u = 1e-2;       ///< variance of the noise added to every u unknown per step (WFObs Qk.u)
  double process_noise_v = 1e-4;       ///< ... every v unknown (WFObs Qk.v)
  double initial_variance_u = 0.10;    ///< variance of a member's initial offset of u (WFObs P0.u: one offset per member)
  double initial_variance_v = 0.10;    ///< ... of v (WFObs P0.v)
  bool estimate_inflow = true;         ///< the inflow speed and direction in the augmented state
  double initial_inflow_sigma_ms = 0.5;        ///< spread of the members' initial inflow speed [m/s]
  double initial_inflow_sigma_deg = 1.0;       ///< ... direction [deg]
  double inflow_walk_ms = 0.01;        ///< random walk of a member's inflow speed per step [m/s]
  double inflow_walk_deg = 0.02;       ///< ... direction per step [deg]
  double member_krylov_rel_tol = 1e-5; ///< the members' GMRES tolerance (the plant's is 1e-13; docs/estimation.md: measured against the sampling error)
  int threads = 1;
  std::uint64_t seed = 1;
  friend bool operator==(const EnkfSettings&, const EnkfSettings&) = default;
};

class Enkf final : public FlowEstimator {
 public:
  /// @param params the controller's model (an inflow schedule, if any, is not used: each member
  ///   carries its own inflow); @param sensors what y holds, on the controller's farm.
  /// @pre settings validated by io/ (members >= 2, variances >= 0, threads >= 1).
  Enkf(const model::ModelParams& params, const solver::SolverOptions& options, const EnkfSettings& settings,
       std::vector<Sensor> sensors);
  ~Enkf() override;
  [[nodiscard]] std::string_view name() const override { return "enkf"; }
  void start(const model::FlowState& initial) override;
  void assimilate(const model::TurbineCommands& q, const Observation& y) override;
  [[nodiscard]] const model::FlowState& estimate() const override { return mean_; }
  [[nodiscard]] InflowEstimate inflow() const override;
  [[nodiscard]] nlohmann::json config_json() const override;

  /// The analysis alone (the first half of assimilate(), for tests and diagnostics): the members
  /// updated with y, not yet stepped.
  void analyse(const model::TurbineCommands& q, const Observation& y);
  /// The members (for tests and diagnostics).
  [[nodiscard]] const std::vector<model::FlowState>& members() const noexcept { return members_; }
  [[nodiscard]] const std::vector<model::FlowState>* ensemble() const override { return &members_; }
  /// Members' inflow speed [m/s] and direction [rad].
  [[nodiscard]] const std::vector<double>& inflow_speeds() const noexcept { return speed_; }
  [[nodiscard]] const std::vector<double>& inflow_directions() const noexcept { return direction_; }
  /// Krylov iterations of each member's last forecast step (for benchmarks and diagnostics).
  [[nodiscard]] const std::vector<int>& krylov_iterations() const noexcept { return iterations_; }

 private:
  class Workers;  // the threads, kept for the filter's life (enkf.cpp)
  /// The analysis's gain from the members' forecast (predicted measurements, anomalies, ρ,
  /// inflation): false if no measurement is present.
  bool prepare_analysis(const model::TurbineCommands& q, const Observation& y);
  /// Member j's analysis update with the gain of prepare_analysis(); `delta` is scratch.
  void apply_analysis(model::WindFarmModel& model, std::size_t j, Eigen::VectorXd& delta);
  void forecast_member(model::WindFarmModel& model, std::size_t j, const model::TurbineCommands& q,
                       Eigen::VectorXd& delta);
  /// Runs body(member, model, scratch) for every member on the threads; a NumericalError of
  /// any member is rethrown for the first failing member, whatever the threads.
  template <class Body>
  void for_each_member(Body&& body);
  void add_to_velocities(model::WindFarmModel& model, model::FlowState& s, const Eigen::VectorXd& delta) const;
  void update_mean();

  EnkfSettings settings_;
  std::vector<Sensor> sensors_;
  std::vector<std::unique_ptr<model::WindFarmModel>> models_;  // one per thread
  std::unique_ptr<Workers> workers_;
  std::vector<model::FlowState> members_;
  std::vector<double> speed_, direction_;
  std::vector<int> iterations_;
  model::FlowState mean_;
  Eigen::MatrixXd rho_xy_full_;  // (nvel + 2) x sensors: the velocity rows localised, the inflow rows 1
  Eigen::MatrixXd rho_yy_full_;
  // The analysis of a step, from prepare_analysis() (sizes fixed at construction: no allocation
  // per step). With K = G S⁻¹, S = ρ_yy ∘ C_yy + R, member j's update is
  // (f − 1) ∘ (x_j − x̄) + G W_j, W = S⁻¹ D (D the innovations of the perturbed observations).
  std::vector<Eigen::Index> used_;  // the sensors present
  Eigen::MatrixXd predicted_;       // sensors x N: each member's predicted measurements
  Eigen::MatrixXd gain_;            // G = ρ_xy ∘ (f ∘ C_xy), (nvel + extra) x used
  Eigen::MatrixXd innovation_w_;    // W, used x N
  Eigen::VectorXd xbar_;            // x̄ of the forecast (nvel + extra)
  Eigen::VectorXd inflate_m1_;      // f − 1 per row (nvel + extra)
  std::vector<Eigen::VectorXd> scratch_;  // per thread, nvel
  std::vector<Eigen::VectorXd> sensor_scratch_;  // per thread, sensors
  long cycle_ = 0;               // assimilations done (the step of the random streams)
  int nu_ = 0, nv_ = 0;
};

}  // namespace wflab::estimation
