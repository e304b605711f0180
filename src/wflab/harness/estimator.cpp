#include "wflab/harness/estimator.hpp"

#include <algorithm>

#include "wflab/core/error.hpp"
#include "wflab/core/suggest.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::harness {

std::vector<std::string> Estimator::names() { return {"perfect"}; }

Estimator::Estimator(const std::string& name) : name_(name) {
  const auto n = names();
  if (std::find(n.begin(), n.end(), name) == n.end()) {
    const std::string hint = did_you_mean(name, n);
    throw ConfigError("estimator", name, "one of " + join_names(n) + (hint.empty() ? "" : "; " + hint));
  }
}

Estimator::~Estimator() = default;
Estimator::Estimator(Estimator&&) noexcept = default;
Estimator& Estimator::operator=(Estimator&&) noexcept = default;

void Estimator::resample_to(const model::ModelParams& plant, const model::ModelParams& controller,
                            const solver::SolverOptions& options) {
  plant_nx_ = plant.nx;
  plant_ny_ = plant.ny;
  target_ = std::make_unique<model::WindFarmModel>(controller, options);
  estimate_ = target_->initial_state();
}

namespace {
// Bilinear interpolation of a plant field (nx_p x ny_p, 1-based (i, J) -> (i-1) ny + J-1) at the
// fractional 0-based indices (a, b).
double bilinear(const std::vector<double>& f, int nx, int ny, double a, double b) {
  const int i0 = std::clamp(static_cast<int>(a), 0, nx - 2), j0 = std::clamp(static_cast<int>(b), 0, ny - 2);
  const double s = a - i0, t = b - j0;
  auto at = [&](int i, int j) { return f[static_cast<std::size_t>(i * ny + j)]; };
  return (1 - s) * (1 - t) * at(i0, j0) + s * (1 - t) * at(i0 + 1, j0) + (1 - s) * t * at(i0, j0 + 1) + s * t * at(i0 + 1, j0 + 1);
}
}  // namespace

const model::FlowState& Estimator::estimate(const model::FlowState& plant_state) {
  if (!target_) {
    estimate_ = plant_state;  // reuses the buffers: no allocation after the first call
    return estimate_;
  }
  const int nx = estimate_.nx, ny = estimate_.ny;
  // Primary coordinates X_i = (i-1) Lx/(Nx-1) on both grids: the plant's 0-based fractional index
  // of the controller's X_i is (i-1)(Nx_p-1)/(Nx-1).
  const double sx = static_cast<double>(plant_nx_ - 1) / (nx - 1), sy = static_cast<double>(plant_ny_ - 1) / (ny - 1);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const auto k = static_cast<std::size_t>(i * ny + j);
      const double a = i * sx, b = j * sy;
      estimate_.u[k] = bilinear(plant_state.u, plant_nx_, plant_ny_, a, b);
      estimate_.v[k] = bilinear(plant_state.v, plant_nx_, plant_ny_, a, b);
      estimate_.p[k] = bilinear(plant_state.p, plant_nx_, plant_ny_, a, b);
    }
  estimate_.time_s = plant_state.time_s;
  estimate_.step = plant_state.step;
  estimate_.x = target_->gather(estimate_);
  return estimate_;
}

}  // namespace wflab::harness
