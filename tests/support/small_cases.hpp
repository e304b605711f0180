#pragma once
/// Test support: small cases that run in milliseconds.
#include "wflab/model/model_params.hpp"

namespace wflab::test_support {

/// 30 x 16 grid, two turbines (the second partly waked), D = 100 m, the paper's constants.
inline model::ModelParams small_two_turbine_case() {
  model::ModelParams p;
  p.length_x = 1500;
  p.length_y = 800;
  p.nx = 30;
  p.ny = 16;
  p.rotor_diameter = 100;
  p.turbines = {{300, 420}, {800, 380}};
  return p;
}

/// 20 x 12 grid with dx = dy = 100 m, three turbines of D = 250 m (rotor cells (i_t; rows) =
/// (5; 4..7), (11; 7..9), (11; 3..5)), mixing length on: the case of the Jacobian and
/// sensitivity checks.
inline model::ModelParams three_turbine_jacobian_case() {
  model::ModelParams p;
  p.length_x = 1900;
  p.length_y = 1100;
  p.nx = 20;
  p.ny = 12;
  p.rotor_diameter = 250;
  p.lm_slope = 0.05;
  p.turbines = {{400, 455}, {1000, 700}, {1000, 300}};
  return p;
}

/// 20 x 12 grid, two turbines, the mixing-length ramp moved into the short domain.
inline model::ModelParams tiny_two_turbine_case() {
  model::ModelParams p;
  p.length_x = 1000;
  p.length_y = 600;
  p.nx = 20;
  p.ny = 12;
  p.rotor_diameter = 100;
  p.d_lower = 60;
  p.d_upper = 600;
  p.turbines = {{250, 330}, {600, 280}};
  return p;
}

}  // namespace wflab::test_support
