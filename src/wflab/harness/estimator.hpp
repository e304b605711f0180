#pragma once
/// @file Flow estimators owned by the harness (STYLE §1). `perfect` hands the controller a copy
/// of the plant state, as in the paper; the name is written into every result.
#include <memory>
#include <string>
#include <vector>

#include "wflab/model/flow_state.hpp"
#include "wflab/model/model_params.hpp"
#include "wflab/solver/solver_options.hpp"

namespace wflab::model {
class WindFarmModel;
}

namespace wflab::harness {

class Estimator {
 public:
  /// @throws ConfigError for an unknown estimator name (lists the known ones).
  explicit Estimator(const std::string& name);
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  ~Estimator();
  Estimator(Estimator&&) noexcept;
  Estimator& operator=(Estimator&&) noexcept;
  /// The estimate X̂_k given the plant state X_k (a copy: the controller cannot reach the plant).
  /// After resample_to(), the plant's fields interpolated onto the controller's grid.
  const model::FlowState& estimate(const model::FlowState& plant_state);
  /// Model mismatch in grid resolution: hand the controller the plant's state on its own grid
  /// (`controller` has other nx, ny over the same lengths). Each field value f[i][J] of the
  /// estimate is the bilinear interpolation of the plant's field at the primary coordinates
  /// (X_i, Y_J) of the controller's grid (the placement the spec uses for turbines, §1.2), and
  /// X̂ gathers the interpolated fields (WindFarmModel::gather).
  /// @pre the plant's and the controller's lengths are equal (checked by harness::run_case).
  void resample_to(const model::ModelParams& plant, const model::ModelParams& controller,
                   const solver::SolverOptions& options);
  /// True after resample_to().
  [[nodiscard]] bool resamples() const noexcept { return target_ != nullptr; }
  [[nodiscard]] static std::vector<std::string> names();

 private:
  std::string name_;
  model::FlowState estimate_;
  int plant_nx_ = 0, plant_ny_ = 0;
  std::unique_ptr<model::WindFarmModel> target_;  ///< the controller's grid, for gather()
};

}  // namespace wflab::harness
