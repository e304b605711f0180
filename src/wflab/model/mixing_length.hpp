#pragma once
/// @file Static mixing-length field of the turbulence model (spec/wfsim-model.md §3).
#include <vector>

#include "wflab/model/grid.hpp"
#include "wflab/model/model_params.hpp"

namespace wflab::model {

/// The field l[i][J] [m] on the points (X'_i, Y_J), Nx*Ny, field-array indexing: per turbine a
/// linear ramp (x_r - d_lower)*lm_slope for d_lower < x_r < d_upper and -D/2 < y_r <= D/2 in the
/// frame rotated by theta = tan(v_inf/u_inf) (sic), summed over turbines, then correlated with
/// the 3x3 disk kernel (MATLAB fspecial('disk',1)) with zero padding.
[[nodiscard]] std::vector<double> mixing_length_field(const Grid& grid, const ModelParams& params);

}  // namespace wflab::model
