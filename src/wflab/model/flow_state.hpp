#pragma once
/// @file The plant state: a plain, copyable value, separate from the model (STYLE §3).
#include <Eigen/Core>
#include <vector>

namespace wflab::model {

/// Flow fields with their ghost values, plus the solution vector of the last linear solve.
///
/// The state is X* (solution of the last solve) together with the ghost-updated field arrays:
/// the ghost update overwrites some p unknowns, so X cannot be rebuilt from the fields
/// (spec §5.4, controllers.md §0.3). Field arrays are Nx*Ny, index (i-1)*Ny + (J-1).
struct FlowState {
  int nx = 0;
  int ny = 0;
  std::vector<double> u;  ///< [m/s]
  std::vector<double> v;  ///< [m/s]
  std::vector<double> p;  ///< [Pa]
  Eigen::VectorXd x;      ///< (u*, v*, p*) of the last solve (initial: the fields' interior values)
  /// x of the state one and two steps earlier (set by WindFarmModel::step; empty when unknown: the
  /// initial state, a state built from a vector, a version-1 checkpoint). Only initial guesses:
  /// the next step's iterative solve starts from their extrapolation in time (issue 17) where
  /// they move smoothly, else from x (issue 28).
  Eigen::VectorXd x_prev;
  Eigen::VectorXd x_prev2;
  double time_s = 0.0;    ///< simulated time of the fields [s]
  long step = 0;          ///< number of steps done since the uniform start (spec §5.1 numbering)
};

}  // namespace wflab::model
