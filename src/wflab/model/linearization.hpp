#pragma once
/// @file Exact Jacobians of the discrete WFSim step (controllers.md §0.3), for SFO and AMPC-RTI.
///
/// The step (spec/wfsim-model.md §2.10, controllers.md eq. 0.1) is
///
///     E(X_k) X_{k+1} = A X_k + b(X_k, q_k),
///
/// with the one-step residual R(Y, X, q) = E(X) Y − A X − b(X, q) (eq. 0.3) and the steady-state
/// residual F_ss(X, q) = (E(X) − A) X − b(X, q) (eq. 0.2). Here
///
/// * A = diag(m) on the u and v unknowns, 0 on p, m = ρΔxΔy/τ, τ = h/2 (spec §2.4);
/// * b = the rest of the right-hand side of the plant's system: the Dirichlet inflow terms
///   a_W u[2][J], a_W v[1][j] (spec §2.6; a_W depends on X), the continuity bc (constant,
///   spec §2.9) and the turbine sources S_x, S_y (spec §4.2);
/// * q = (C'_T of every turbine, yaw of every turbine [rad]) (controllers.md §0 notation).
///
/// This class differentiates them exactly, as functions of the solution vector X (spec §1.3).
/// E and b depend on X through the field arrays, which are X scattered into the fields plus the
/// ghost update (WindFarmModel::state_from_vector): every ghost value is a copy of one unknown
/// (zero-gradient boundaries, spec §5.4) and is differentiated as that unknown; inflow values
/// are constants. Only u and v enter E and b nonlinearly; the pressure couplings B1, B2 are
/// constant, so no Jacobian here depends on p or has a non-zero p column.
///
/// Pieces (all n×n unless noted, n = Grid::n()):
///
/// * J_E(X; Y) = ∂[E(X) Y]/∂X (Y held fixed): upwind coefficients max(±F, 0) of spec §2.2 and
///   the mixing-length terms ℓ² |Δu| of spec §2.3 (incl. WFSim's i+1 shift in T_s), with the
///   boundary modifications of spec §2.6, through every field value they read.
/// * ∂b/∂X: derivative of the inflow terms (through a_W) and of the actuator forcing through the
///   rotor-cell velocities ū = u[i_t][J], v̄ = ½(v[i_t][J] + v[i_t][J+1]) (spec §4.1–4.2), incl.
///   the lateral force on the three v columns i_t..i_t+2 from the second rotor row on.
/// * A, and 𝒜(X, q; Y) = A + ∂b/∂X − J_E(X; Y) (eq. 0.4), so that ∂R/∂X = −𝒜, ∂R/∂Y = E(X).
/// * K(X, q) = E(X) − 𝒜(X, q; X) = ∂F_ss/∂X (controllers.md §1.2).
/// * B = ∂b/∂q (n × 2N): column t is ∂b/∂C'_T,t ("b_ct"), column N + t is ∂b/∂yaw_t per
///   **radian** ("b_yaw"); controllers convert to degrees (controllers.md §0.2). ∂R/∂q = −B.
/// * C = ∂P/∂X (N × n) and D = ∂P/∂q (N × 2N: two diagonal blocks, yaw per radian) of the
///   plant's power P_t = c_p ½ρA C'_T (1/n_t) Σ_J (cos γ_t U_J)³ (spec §4.3, controllers.md
///   eq. 0.5), with U_J = |(ū_J, v̄_J)|.
///
/// Convention at the kinks of the piecewise-smooth model: d/dx max(x, 0) = 1 for x > 0, else 0;
/// d/dx |x| = sign(x) with sign(0) = 0. (The |Δu| of a mixing-length term across a
/// zero-gradient boundary is identically 0 as a function of X, so sign(0) = 0 is also the exact
/// derivative there.) Where two turbines share forcing cells the later one overwrites the earlier
/// (spec §1.5); the Jacobians follow the same rule.
///
/// Every matrix has a fixed sparsity pattern built in the constructor; an assemble_*() call only
/// writes values (no allocation), so a solver can analyze a pattern once. Accessors return the
/// matrices of the last assemble_*() call that wrote them. The linearisation point is given as a
/// FlowState whose fields are ghost-consistent with its solution vector x (a state produced by
/// WindFarmModel::step, initial_state or state_from_vector); only its u and v fields (and, where
/// Y = X, its x) are read. Checked against central finite differences of R, F_ss and P in
/// tests/physics/test_linearization.cpp.
#include <Eigen/Core>
#include <vector>

#include "wflab/model/discretization.hpp"
#include "wflab/model/flow_state.hpp"
#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/solver/linear_solver.hpp"

namespace wflab::model {

class WindFarmModel;

/// Which derivative terms of ∂[E(X)X − b(X, q)]/∂X the Jacobians keep. All true: the exact
/// Jacobians of the file comment. wfsim_linear(): the terms WFSim's own "Linearversion" system
/// matrices leave out (TUDelft-DataDrivenControl/WFSim, bin/core/Turbulence.m,
/// BoundaryConditions.m, Actuator.m; docs/optimum.md "WFSim's linearisation"), for SFO with the
/// sensitivity the paper most likely used (wfsim-model.md §9 item 6). A dropped term only has its
/// values zeroed: the patterns stay the same.
struct DerivativeTerms {
  /// ∂T/∂X of the mixing-length coefficients T = ρℓ²(…)|Δu| (u rows) and |Δv| (v rows) times
  /// the velocity differences they multiply (spec §2.3). WFSim keeps T itself in its stencil
  /// (frozen) and comments its derivative out (Turbulence.m, "if Linearversion"). Includes the
  /// T_w of the v inflow term a_W(2, j) v[1][j] of b (WFSim zeroes that term's whole derivative,
  /// BoundaryConditions.m `bby = 0.*...`; its convective part is identically 0 here, u[2][·] being
  /// the fixed inflow, so only T_w's derivative is left, and only where ℓ reaches the inflow).
  bool mixing_length_gradient = true;
  /// ∂S_x/∂v: the axial force's dependence on the lateral velocity through U² = ū² + v̄²
  /// (spec §4.1). WFSim's actuator state derivative is block diagonal (u rows: u only).
  bool forcing_x_lateral_velocity = true;
  /// ∂S_y/∂u: the lateral force's dependence on the streamwise rotor velocity. WFSim's actuator
  /// state derivative is block diagonal (v rows: v only).
  bool forcing_y_streamwise_velocity = true;

  [[nodiscard]] static DerivativeTerms exact() { return {}; }
  [[nodiscard]] static DerivativeTerms wfsim_linear() { return {false, false, false}; }
  [[nodiscard]] bool is_exact() const noexcept {
    return mixing_length_gradient && forcing_x_lateral_velocity && forcing_y_streamwise_velocity;
  }
};

/// The Jacobians of the file comment for one case (grid, parameters, rotor cells): patterns
/// built once, values assembled at any state and inputs. Like WindFarmModel it holds no flow
/// state, only scratch, so a controller keeps one next to its own model instance.
class Linearization {
 public:
  /// Patterns for this grid, parameters and rotor cells (the same preconditions as
  /// Discretization).
  Linearization(const Grid& grid, const ModelParams& params, std::vector<RotorCells> rotors,
                const DerivativeTerms& terms = {});
  /// For the grid, parameters and rotors of `model`.
  explicit Linearization(const WindFarmModel& model, const DerivativeTerms& terms = {});
  ~Linearization();
  Linearization(const Linearization&) = delete;
  Linearization& operator=(const Linearization&) = delete;

  [[nodiscard]] int size() const noexcept { return grid_.n(); }
  [[nodiscard]] int num_turbines() const noexcept { return static_cast<int>(rotors_.size()); }
  [[nodiscard]] const DerivativeTerms& terms() const noexcept { return terms_; }

  /// J_E(X; Y) = ∂[E(X) Y]/∂X at the fields of `at`; only the u, v entries of y are read.
  /// Non-zero only in u/v rows and u/v columns. @pre y.size() == size().
  const solver::SparseMatrix& assemble_convective_jacobian(const FlowState& at, const Eigen::VectorXd& y);
  [[nodiscard]] const solver::SparseMatrix& convective_jacobian() const noexcept { return je_.matrix; }

  /// ∂b/∂X at (X, q): rows of the inflow equations (u at i = 3, v at I = 2) and of the
  /// turbine sources. @pre commands have one entry per turbine (as for step()).
  const solver::SparseMatrix& assemble_rhs_jacobian(const FlowState& at, const TurbineCommands& commands);
  [[nodiscard]] const solver::SparseMatrix& rhs_jacobian() const noexcept { return db_.matrix; }

  /// A = diag(m, …, m, 0, …, 0), m = ρΔxΔy/τ on the u and v unknowns (constant).
  [[nodiscard]] const solver::SparseMatrix& time_matrix() const noexcept { return time_matrix_; }

  /// 𝒜(X, q; Y) = A + ∂b/∂X − J_E(X; Y) (eq. 0.4; AMPC uses Y = X_{j+1}). Also rewrites
  /// convective_jacobian() and rhs_jacobian().
  const solver::SparseMatrix& assemble_state_matrix(const FlowState& at, const TurbineCommands& commands,
                                                    const Eigen::VectorXd& y);
  [[nodiscard]] const solver::SparseMatrix& state_matrix() const noexcept { return state_matrix_.matrix; }

  /// K = E(X) − 𝒜(X, q; X) = E(X) − A − ∂b/∂X + J_E(X; X) = ∂F_ss/∂X (eq. 0.2, §1.2), with
  /// Y = X = at.x. The pattern (E's plus the Jacobians') is the same for every call, so a direct
  /// solver can analyze it once. Also rewrites convective_jacobian() and rhs_jacobian().
  const solver::SparseMatrix& assemble_steady_jacobian(const FlowState& at, const TurbineCommands& commands);
  [[nodiscard]] const solver::SparseMatrix& steady_jacobian() const noexcept { return steady_.matrix; }

  /// B = ∂b/∂q (n × 2N): columns 0..N−1 per unit C'_T, N..2N−1 per radian of yaw.
  const solver::SparseMatrix& assemble_input_matrix(const FlowState& at, const TurbineCommands& commands);
  [[nodiscard]] const solver::SparseMatrix& input_matrix() const noexcept { return input_.matrix; }

  /// C = ∂P/∂X (N × n) and D = ∂P/∂q (N × 2N, yaw per radian) of the plant's power (spec §4.3):
  /// D(t, t) = P_t / C'_T,t, D(t, N + t) = −3 tan(γ_t) P_t (both computed without dividing).
  void assemble_power_jacobians(const FlowState& at, const TurbineCommands& commands);
  [[nodiscard]] const solver::SparseMatrix& power_state_jacobian() const noexcept { return power_.matrix; }
  [[nodiscard]] const Eigen::MatrixXd& power_input_jacobian() const noexcept { return power_input_; }

  /// C_F = ∂F/∂X (N × n) and D_F = ∂F/∂q (N × 2N, yaw per radian) of the rotor thrust force
  /// F_t = c_f ½ρA C'_T (1/n_t) Σ_J (cos γ_t U_J)² (TurbineOutputs::thrust, spec §4.2):
  /// D_F(t, t) = F_t / C'_T,t, D_F(t, N + t) = −2 tan(γ_t) F_t (both computed without dividing).
  void assemble_thrust_jacobians(const FlowState& at, const TurbineCommands& commands);
  [[nodiscard]] const solver::SparseMatrix& thrust_state_jacobian() const noexcept { return thrust_.matrix; }
  [[nodiscard]] const Eigen::MatrixXd& thrust_input_jacobian() const noexcept { return thrust_input_; }

  /// Everything the SFO sensitivity S = C K⁻¹ B + D needs (controllers.md eq. 1.2), at one
  /// point: K, B, C and D.
  void assemble_steady_linearization(const FlowState& at, const TurbineCommands& commands);

 private:
  /// A sparse matrix with a fixed pattern and the list ("tape") of value slots that one
  /// evaluation adds to, in the order the evaluation emits its contributions.
  struct TapedMatrix {
    solver::SparseMatrix matrix;
    std::vector<int> slots;
  };
  class PatternSink;
  class ValueSink;

  template <class Sink>
  void emit_convective(Sink& sink, const FlowState& at, const Eigen::VectorXd& y) const;
  template <class Sink>
  void emit_rhs(Sink& sink, const FlowState& at, const TurbineCommands& commands) const;
  template <class Sink>
  void emit_input(Sink& sink, const FlowState& at, const TurbineCommands& commands) const;
  template <class Sink, class Factor, class Cell>
  void emit_rotor_output(Sink& sink, const FlowState& at, Factor factor, Cell cell) const;
  template <class Sink>
  void emit_power(Sink& sink, const FlowState& at, const TurbineCommands& commands) const;
  template <class Sink>
  void emit_thrust(Sink& sink, const FlowState& at, const TurbineCommands& commands) const;

  void check_point(const FlowState& at, const TurbineCommands& commands) const;
  /// The mixing length for the inflow direction of `at`; @throws ConfigError if it reaches a cell
  /// outside lm_mask_ (a direction the case's inflow and schedule do not have).
  void update_mixing_length(const FlowState& at);

  Grid grid_;
  ModelParams params_;
  std::vector<RotorCells> rotors_;
  DerivativeTerms terms_;
  Discretization disc_;  // assembles E(X) − A for K
  std::vector<int> u_source_;  // field index -> u unknown it holds or copies, -1 for inflow values
  std::vector<int> v_source_;  // field index -> v unknown, -1 for inflow values
  struct Source {              // one forcing row and the rotor cell (turbine, J) that owns it
    int row;
    int turbine;
    int j;
    bool lateral;  // v row (S_y) or u row (S_x)
  };
  std::vector<Source> sources_;
  std::vector<char> lm_mask_;  // field cells whose mixing-length terms the patterns hold

  TapedMatrix je_;
  TapedMatrix db_;
  TapedMatrix input_;
  TapedMatrix power_;
  TapedMatrix thrust_;
  solver::SparseMatrix time_matrix_;
  Eigen::MatrixXd power_input_;
  Eigen::MatrixXd thrust_input_;
  // Combinations, with slot maps from their terms: 𝒜 = A + ∂b/∂X − J_E and K = (E − A) − ∂b/∂X + J_E.
  struct Combination {
    solver::SparseMatrix matrix;
    std::vector<int> from_base;  // slot of the base term (A for 𝒜, E − A for K) -> slot here
    std::vector<int> from_db;    // slot of ∂b/∂X -> slot here
    std::vector<int> from_je;    // slot of J_E -> slot here
  };
  Combination state_matrix_;
  Combination steady_;
};

}  // namespace wflab::model
