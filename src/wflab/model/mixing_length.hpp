#pragma once
/// @file Static mixing-length field of the turbulence model (spec/wfsim-model.md §3).
#include <cmath>
#include <vector>

#include "wflab/model/grid.hpp"
#include "wflab/model/model_params.hpp"

namespace wflab::model {

/// The field l[i][J] [m] on the points (X'_i, Y_J), Nx*Ny, field-array indexing: per turbine a
/// linear ramp (x_r - d_lower)*lm_slope for d_lower < x_r < d_upper and -D/2 < y_r <= D/2 in the
/// frame rotated by theta = tan(v_inf/u_inf) (sic), summed over turbines, then correlated with
/// the 3x3 disk kernel (MATLAB fspecial('disk',1)) with zero padding.
[[nodiscard]] std::vector<double> mixing_length_field(const Grid& grid, const ModelParams& params);

/// The same in the frame rotated by `theta` [rad] (the inflow direction of a time-varying
/// inflow, spec §10: theta = tan(v/u) of the inflow at that time).
[[nodiscard]] std::vector<double> mixing_length_field(const Grid& grid, const ModelParams& params, double theta);

/// WFSim's rotation angle of the mixing-length frame for an inflow (u, v): tan(v/u) (sic, spec §3).
[[nodiscard]] inline double mixing_length_angle(double u, double v) { return std::tan(v / u); }

}  // namespace wflab::model
