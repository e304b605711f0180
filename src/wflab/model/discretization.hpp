#pragma once
/// @file Finite-volume discretisation of one WFSim time step into E(X) X⁺ = A X + b
/// (spec/wfsim-model.md §2, §4.2). The sparsity pattern is fixed at construction; assemble()
/// only writes values, so the linear solver's symbolic analysis is done once.
#include <Eigen/Core>
#include <span>
#include <vector>

#include "wflab/model/grid.hpp"
#include "wflab/model/layout.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/model/turbine.hpp"
#include "wflab/model/turbine_commands.hpp"
#include "wflab/solver/linear_solver.hpp"

namespace wflab::model {

class Discretization {
 public:
  /// @pre every rotor fits the equations (3 <= i_t, i_t + 2 <= Nx-1, 2 <= J_lo, J_hi + 1 <= Ny-1),
  /// which io/config validates.
  Discretization(const Grid& grid, const ModelParams& params, std::vector<RotorCells> rotors);

  /// Assembles E from the fields (u, v) (coefficients frozen at this iterate, spec §2.1–2.6) and
  /// rhs = m (u_time, v_time) + boundary terms + turbine sources (spec §2.7, §4.2), with the
  /// time-term coefficient m = ρΔxΔy/tau (tau = h/2; pass with_time_term = false for the steady
  /// first step of start_uniform = false). Field arrays are Nx*Ny with valid ghost values.
  void assemble(std::span<const double> u, std::span<const double> v, std::span<const double> u_time,
                std::span<const double> v_time, bool with_time_term, const TurbineCommands& commands);

  [[nodiscard]] const solver::SparseMatrix& matrix() const noexcept { return matrix_; }
  /// The central coefficient a_P of momentum row r (r < nu + nv) of the last assemble().
  [[nodiscard]] double central_coefficient(int r) const {
    const int nu = grid_.nu();
    const int slot = r < nu ? u_slots_[static_cast<std::size_t>(r)].p : v_slots_[static_cast<std::size_t>(r - nu)].p;
    return matrix_.valuePtr()[slot];
  }
  [[nodiscard]] const Eigen::VectorXd& rhs() const noexcept { return rhs_; }
  [[nodiscard]] solver::SaddlePointBlocks blocks() const noexcept {
    return {grid_.nu() + grid_.nv(), grid_.np()};
  }
  /// Rebuilds the mixing-length field if the inflow direction of the fields (u, v) — the angle
  /// tan(v/u) at the inflow corner (1, 1) — differs from the one it was built for (spec §10: a
  /// direction schedule rotates it; a constant or speed-only inflow never rebuilds it).
  /// assemble() calls it; a user of mixing_length() without assemble() calls it first.
  void update_mixing_length(std::span<const double> u, std::span<const double> v);
  /// Mixing-length field l [m] (spec §3), field-array indexing.
  [[nodiscard]] const std::vector<double>& mixing_length() const noexcept { return mixing_length_; }
  /// Time-term coefficient m = ρΔxΔy/tau with tau = h/2 [kg/s].
  [[nodiscard]] double time_coefficient() const noexcept { return m_; }
  /// Turbine t's actuator-disk constants.
  [[nodiscard]] const ActuatorParams& actuator(std::size_t t) const noexcept { return actuators_[t]; }

 private:
  struct RowSlots {  // value positions of the five momentum-stencil entries (-1: not in the row)
    int p, e, w, n, s;
  };
  void build_pattern();
  void add_turbine_sources(std::span<const double> u, std::span<const double> v,
                           const TurbineCommands& commands);

  Grid grid_;
  ModelParams params_;
  std::vector<RotorCells> rotors_;
  std::vector<ActuatorParams> actuators_;  // one per turbine
  double mixing_length_angle_;  // the frame angle mixing_length_ was built for
  std::vector<double> mixing_length_;
  double m_;
  solver::SparseMatrix matrix_;
  Eigen::VectorXd rhs_;
  std::vector<RowSlots> u_slots_;
  std::vector<RowSlots> v_slots_;
  std::vector<double> source_;       // turbine sources, overwritten turbine by turbine
  std::vector<int> source_rows_;     // rows that carry a source
  std::vector<double> thrust_;       // per rotor cell, scratch
};

}  // namespace wflab::model
