#pragma once
/// @file Mapping of turbines to grid cells (spec/wfsim-model.md §1.4).
#include <vector>

#include "wflab/model/grid.hpp"
#include "wflab/model/model_params.hpp"

namespace wflab::model {

/// Cells of one rotor: the u column i_t and the rotor rows R_t = {j_lo..j_hi} (1-based).
struct RotorCells {
  int column = 0;
  int j_lo = 0;
  int j_hi = 0;
  [[nodiscard]] int count() const { return j_hi - j_lo + 1; }
};

/// i_t = argmin |X_i - x|, J_lo / J_hi = argmin |Y_J - (y -/+ D/2)|, ties to the smallest index.
[[nodiscard]] RotorCells locate_rotor(const Grid& grid, const TurbinePosition& pos, double diameter);

/// locate_rotor for every turbine, in order.
[[nodiscard]] std::vector<RotorCells> locate_rotors(const Grid& grid, const ModelParams& params);

}  // namespace wflab::model
