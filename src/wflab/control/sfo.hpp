#pragma once
/// @file Sequential feedback optimisation (SFO), controllers.md §1 ([BENCH] §3.1, Eq. (7)–(11)).
///
/// Cost of the steady-state problem (controllers.md eq. 1.1 context):
///
///     J(ν, γ, y) = ((1ᵀy − P_ref)/P_ref)² + μ‖ν‖² + μ_γ‖γ_deg‖²,
///
/// ν = C'_T, γ = yaw, y = turbine powers [W]. At an update call k the controller linearises its
/// own model at (X̂_k, q_{k−1}) (the flow estimate and the inputs applied during the last step,
/// controllers.md §0.1), computes the sensitivity S_k = C K⁻¹ B + D (eq. 1.2, model/sensitivity)
/// and takes one projected gradient step with the *measured* total power P_{k−1} (eq. 1.3):
///
///     ν_k = Π_[ν_min, ν_max](ν_{k−1} − α_ν (2μ ν_{k−1} + c S_νᵀ 1)),
///     γ_k = Π_[γ_min, γ_max](γ_{k−1} − α_γ (2μ_γ γ_{k−1} + c S_γᵀ 1)),   c = 2(P_{k−1} − P_ref)/P_ref²
///
/// (∇_y J = c 1, so only Sᵀ1 is needed: the forward mode forms S with 2N solves and sums its
/// columns, the adjoint mode gets Sᵀ1 from one transposed solve; they agree to round-off).
///
/// Units (controllers.md §0.2): the config states μ_γ per deg² and α_γ for a step written in
/// degrees; inside, everything is radians: μ_γ,rad = μ_γ (180/π)², α_γ,rad = α_γ (π/180)², so a
/// run configured in degrees is, to round-off, the run with these radian coefficients
/// (SfoCoefficients, tested in tests/unit/control/test_sfo.cpp).
///
/// Rates: the controller is called every plant step. It updates at calls 0, T, 2T, …
/// (T = plant_steps_per_update) and holds its last command in between; it relinearises at
/// updates 0, M, 2M, … (M = relinearize_every, the multi-timescale variant of §1.4) and
/// between refreshes reuses the whole frozen S (as Sᵀ1), with the current ν, γ and P_{k−1}.
///
/// Loads and actuator activity (issue 25, extensions; both off by default, and then the update is
/// the one above bit for bit):
/// * a thrust penalty in the steady cost, J + w_F Σ_i (F_i / F_ref)², F_i the rotor thrust
///   (TurbineOutputs::thrust) of the controller's model at (X̂_k, q_{k−1}); its gradient is
///   S_Fᵀ (2 w_F F / F_ref²), S_F = C_F K⁻¹ B + D_F the thrust's sensitivity at the same point
///   (model::SteadySensitivity::thrust_adjoint, one more transposed solve, or thrust_forward);
/// * a yaw drive inside the controller (control/yaw_actuator.hpp: rate limit, dead band): the
///   gradient step then moves SFO's own yaw iterate γ̃ (from γ̃_{k−1}, not from the applied yaw),
///   and the command follows γ̃ through the drive's constraints from the applied yaw.
///
/// Needs the flow estimate (needs_flow_estimate() = true); never touches the plant: its model is
/// its own WindFarmModel built from ControlSetup::model_params.
#include <Eigen/Core>
#include <memory>

#include "wflab/control/controller.hpp"
#include "wflab/control/settings.hpp"
#include "wflab/control/yaw_actuator.hpp"
#include "wflab/model/sensitivity.hpp"

namespace wflab::model {
class WindFarmModel;
}

namespace wflab::control {

/// How Sᵀ∇_yJ is computed (controllers.md §1.2).
enum class SensitivitySolve {
  forward,  ///< one LU of K, K Z = B with 2N right-hand sides, S = C Z + D (S kept for logging)
  adjoint,  ///< one transposed solve Kᵀ λ = Cᵀ1, Sᵀ1 = Bᵀλ + Dᵀ1
};

/// Which K = ∂F_ss/∂X enters S (the state part of the sensitivity, controllers.md eq. 1.2).
enum class SensitivityModel {
  exact,         ///< the exact Jacobian (model::DerivativeTerms::exact())
  wfsim_linear,  ///< WFSim's "Linearversion" terms only (model::DerivativeTerms::wfsim_linear(), docs/optimum.md)
};

/// SFO settings as written in a case file (controllers.md §7; yaw quantities per degree).
struct SfoConfig {
  double p_ref_w = 18e6;            ///< P_ref [W] (> 0)
  double mu = 2.8e-3;               ///< μ, weight of ‖ν‖² [1/(C'_T)²] (>= 0)
  double mu_yaw_per_deg2 = 1.5e-5;  ///< μ_γ, weight of ‖γ_deg‖² [1/deg²] (>= 0)
  double step_ct = 0.3;             ///< α_ν [(C'_T)²] (>= 0; 0 freezes C'_T)
  double step_yaw_deg = 10.0;       ///< α_γ of γ_deg ← γ_deg − α_γ ∂J/∂γ_deg [deg²] (>= 0)
  long plant_steps_per_update = 1;  ///< T: one update every T plant steps (>= 1)
  long relinearize_every = 1;       ///< M: fresh S every M updates (>= 1; 1 = the benchmark)
  /// adjoint (the default): one transposed solve for Sᵀ1, all the update needs; forward: the
  /// whole S (2N solves).
  SensitivitySolve sensitivity_solve = SensitivitySolve::adjoint;
  model::OutputJacobian output_jacobian = model::OutputJacobian::exact;
  /// Extension: the K of S, exact or WFSim's approximate linearisation (its dropped terms in
  /// model::DerivativeTerms). SFO converges to the fixed point of the sensitivity it is given.
  SensitivityModel sensitivity = SensitivityModel::exact;
  /// Extension (not in controllers.md): with sensitivity_solve = adjoint, factorize K only at
  /// every R-th relinearisation and solve Kᵀλ = Cᵀ1 in between by iterative refinement with the
  /// last factorization, warm-started from the previous λ (model::AdjointRefinement, relative
  /// residual 1e-12). S stays fresh (a new K, B, C, D every update); only the factorization is
  /// reused. 1 = a direct solve every time (history-free). Default 10: on the paper case the
  /// update takes 0.2x the forward mode's time and the powers over 3000 s stay within 3e-12 of
  /// it (docs/performance.md). Must be 1 with forward (read() makes it 1 there unless it is set).
  long adjoint_refactor_every = 10;
  /// w_F, weight of the thrust penalty Σ_i (F_i / F_ref)² in J (>= 0; 0 = the paper's J).
  /// With w_F > 0, relinearize_every must be 1 (the penalty's gradient is evaluated every update).
  double thrust_weight = 0.0;
  double thrust_ref_n = 1e6;  ///< F_ref [N] (> 0)
  /// The controller's own yaw drive (keys yaw_rate_limit_deg_s, yaw_dead_band_deg; 0 = none).
  YawActuatorConfig yaw_actuator;
};

/// The same settings with every yaw quantity in radians: what the update law uses.
struct SfoCoefficients {
  double p_ref_w = 18e6;    ///< [W]
  double mu = 2.8e-3;       ///< [1/(C'_T)²]
  double mu_yaw = 0.0;      ///< μ_γ,rad [1/rad²]
  double step_ct = 0.3;     ///< α_ν
  double step_yaw = 0.0;    ///< α_γ,rad of γ_rad ← γ_rad − α_γ,rad ∂J/∂γ_rad [rad²]
  long plant_steps_per_update = 1;
  long relinearize_every = 1;
  SensitivitySolve sensitivity_solve = SensitivitySolve::adjoint;
  model::OutputJacobian output_jacobian = model::OutputJacobian::exact;
  SensitivityModel sensitivity = SensitivityModel::exact;
  long adjoint_refactor_every = 10;
  double thrust_weight = 0.0;
  double thrust_ref_n = 1e6;
  YawActuatorConfig yaw_actuator;

  /// μ_γ,rad = μ_γ (180/π)², α_γ,rad = α_γ (π/180)² (controllers.md §0.2); the rest copied.
  [[nodiscard]] static SfoCoefficients from_config(const SfoConfig& config);
  /// The inverse conversion (for config_json of a controller built from coefficients).
  [[nodiscard]] SfoConfig to_config() const;
};

/// Config names of the enums: "forward"/"adjoint", "exact"/"simplified".
[[nodiscard]] std::string_view to_string(SensitivitySolve s);
[[nodiscard]] std::string_view to_string(model::OutputJacobian o);
/// "exact"/"wfsim_linear".
[[nodiscard]] std::string_view to_string(SensitivityModel s);

class Sfo final : public Controller {
 public:
  /// Reads every SfoConfig field from `settings` (keys as in SfoConfig; range problems are
  /// recorded in settings and thrown by its finish()).
  explicit Sfo(Settings& settings);
  /// @throws ConfigError (key "sfo.<field>", value, allowed) for an out-of-range field.
  explicit Sfo(const SfoConfig& config);
  /// Internal radian coefficients (tests of the degree conversion).
  /// @throws ConfigError as for SfoConfig.
  explicit Sfo(const SfoCoefficients& coefficients);
  ~Sfo() override;

  [[nodiscard]] std::string_view name() const override { return "sfo"; }
  [[nodiscard]] bool needs_flow_estimate() const override { return true; }
  /// Builds the controller's own model from setup.model_params and resets the counters; the
  /// first command is setup.initial_commands projected onto the bounds.
  /// @throws ConfigError if setup.n_turbines, the turbines of setup.model_params and the
  /// entries of setup.initial_commands do not all agree.
  void reset(const ControlSetup& setup) override;
  /// One call of the timeline of controllers.md §0.1.
  /// @pre m.flow_estimate (a state of this model's grid), m.applied and m.power_w (N entries).
  /// @throws NumericalError if K is singular at the linearisation point.
  model::TurbineCommands update(const Measurements& m) override;
  /// "sfo_J" (cost at the last step's inputs and measured power, with the thrust penalty if it is on), "sfo_P_measured_W" (the measured
  /// farm power P_{k−1} the cost used: a step behind the plant's P_total_W column and with the
  /// power noise, if any), "sfo_max_abs_yaw_deg" (of the returned command).
  [[nodiscard]] std::vector<std::string> signal_names() const override;
  void signals(std::span<double> out) const override;
  /// {"updated", "relinearized", "factorized", "linear_solves"} of the last call.
  [[nodiscard]] nlohmann::json stats() const override;
  /// Every SfoConfig field (degree-based names).
  [[nodiscard]] nlohmann::json config_json() const override;

  [[nodiscard]] const SfoCoefficients& coefficients() const noexcept { return coef_; }
  /// S of the last relinearisation (forward mode only; N × 2N, yaw columns per **degree**),
  /// empty before it or in adjoint mode.
  [[nodiscard]] const Eigen::MatrixXd& sensitivity_per_deg() const noexcept { return s_per_deg_; }
  /// Sᵀ1 of the last relinearisation (2N, yaw entries per radian).
  [[nodiscard]] const Eigen::VectorXd& sensitivity_sum() const noexcept { return s_sum_; }

 private:
  [[nodiscard]] double cost(const model::TurbineCommands& q, double p_total) const;

  SfoConfig config_;
  SfoCoefficients coef_;
  ControlSetup setup_;
  std::unique_ptr<model::WindFarmModel> model_;
  std::unique_ptr<model::SteadySensitivity> sensitivity_;
  model::TurbineCommands commands_;
  long calls_ = 0;
  long updates_ = 0;
  Eigen::VectorXd s_sum_;       // Sᵀ1 (yaw per rad), frozen between relinearisations
  Eigen::VectorXd thrust_grad_;  // S_Fᵀ (2 w_F F / F_ref²) (yaw per rad), thrust penalty on
  double last_thrust_penalty_ = 0.0;
  YawActuator yaw_drive_;
  std::vector<double> yaw_target_;  // γ̃, SFO's own yaw iterate (yaw drive on)
  Eigen::MatrixXd s_per_deg_;   // S for logging (forward mode)
  double last_cost_ = 0.0;
  double last_power_ = 0.0;
  bool last_updated_ = false;
  bool last_relinearized_ = false;
  bool last_factorized_ = false;
  int last_solves_ = 0;
};

}  // namespace wflab::control
