#include "wflab/model/discretization.hpp"

#include <algorithm>
#include <cmath>

#include "wflab/core/assert.hpp"
#include "wflab/model/mixing_length.hpp"

namespace wflab::model {

namespace {
int find_slot(const solver::SparseMatrix& m, int row, int col) {
  if (row < 0 || col < 0) return -1;
  const int* begin = m.innerIndexPtr() + m.outerIndexPtr()[col];
  const int* end = m.innerIndexPtr() + m.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  WFLAB_DEMAND(it != end && *it == row);
  return static_cast<int>(it - m.innerIndexPtr());
}
std::vector<ActuatorParams> actuators_of(const ModelParams& p) {
  std::vector<ActuatorParams> out;
  for (std::size_t t = 0; t < p.turbines.size(); ++t)
    out.push_back({p.rho, p.force_scale_of(t), p.power_scale_of(t), p.diameter_of(t)});
  return out;
}
}  // namespace

Discretization::Discretization(const Grid& grid, const ModelParams& params, std::vector<RotorCells> rotors)
    : grid_(grid),
      params_(params),
      rotors_(std::move(rotors)),
      actuators_(actuators_of(params)),
      mixing_length_angle_(mixing_length_angle(params.u_inf, params.v_inf)),
      mixing_length_(mixing_length_field(grid, params, mixing_length_angle_)),
      m_(params.rho * grid.dx() * grid.dy() / (params.dt / 2.0)),  // tau = h/2 (spec §2.4)
      rhs_(grid.n()),
      source_(static_cast<std::size_t>(grid.nu() + grid.nv()), 0.0) {
  build_pattern();
  int max_cells = 0;
  for (const auto& r : rotors_) {
    max_cells = std::max(max_cells, r.count());
    for (int j = r.j_lo; j <= r.j_hi; ++j) source_rows_.push_back(grid_.u_unknown(r.column, j));
    for (int i = r.column; i <= r.column + 2; ++i)
      for (int j = r.j_lo + 1; j <= r.j_hi; ++j) source_rows_.push_back(grid_.v_unknown(i, j));
  }
  std::sort(source_rows_.begin(), source_rows_.end());
  source_rows_.erase(std::unique(source_rows_.begin(), source_rows_.end()), source_rows_.end());
  for (int r : source_rows_) WFLAB_DEMAND(r >= 0);
  thrust_.assign(static_cast<std::size_t>(max_cells), 0.0);
}

void Discretization::build_pattern() {
  const int nx = grid_.nx();
  const int ny = grid_.ny();
  const double dx = grid_.dx();
  const double dy = grid_.dy();
  using Triplet = Eigen::Triplet<double, int>;
  std::vector<Triplet> t;
  t.reserve(static_cast<std::size_t>(grid_.n()) * 7);

  // Momentum stencils (values written by assemble()) and the constant pressure couplings
  // B1 (u rows), B2 (v rows) with their continuity transposes B1ᵀ, 2B2ᵀ (spec §2.8–2.9).
  auto add_stencil = [&](int row, int e, int w, int n, int s) {
    t.emplace_back(row, row, 0.0);
    for (int c : {e, w, n, s})
      if (c >= 0) t.emplace_back(row, c, 0.0);
  };
  auto add_coupling = [&](int vel_row, int p_col, double value, double continuity_factor) {
    t.emplace_back(vel_row, p_col, value);
    t.emplace_back(p_col, vel_row, continuity_factor * value);
  };
  for (int i = 3; i <= nx - 1; ++i) {
    for (int j = 2; j <= ny - 1; ++j) {
      const int r = grid_.u_unknown(i, j);
      add_stencil(r, grid_.u_unknown(i + 1, j), grid_.u_unknown(i - 1, j), grid_.u_unknown(i, j + 1),
                  grid_.u_unknown(i, j - 1));
      if (i != nx - 1) add_coupling(r, grid_.p_unknown(i, j), dy, 1.0);  // p = 0 at the outlet
      add_coupling(r, grid_.p_unknown(i - 1, j), -dy, 1.0);
    }
  }
  for (int i = 2; i <= nx - 1; ++i) {
    for (int j = 3; j <= ny - 1; ++j) {
      const int r = grid_.v_unknown(i, j);
      add_stencil(r, grid_.v_unknown(i + 1, j), grid_.v_unknown(i - 1, j), grid_.v_unknown(i, j + 1),
                  grid_.v_unknown(i, j - 1));
      if (j != ny - 1) add_coupling(r, grid_.p_unknown(i, j), dx, 2.0);
      if (j != 3) add_coupling(r, grid_.p_unknown(i, j - 1), -dx, 2.0);
    }
  }
  matrix_.resize(grid_.n(), grid_.n());
  matrix_.setFromTriplets(t.begin(), t.end());
  matrix_.makeCompressed();

  u_slots_.resize(static_cast<std::size_t>(grid_.nu()));
  for (int i = 3; i <= nx - 1; ++i) {
    for (int j = 2; j <= ny - 1; ++j) {
      const int r = grid_.u_unknown(i, j);
      u_slots_[r] = {find_slot(matrix_, r, r), find_slot(matrix_, r, grid_.u_unknown(i + 1, j)),
                     find_slot(matrix_, r, grid_.u_unknown(i - 1, j)),
                     find_slot(matrix_, r, grid_.u_unknown(i, j + 1)),
                     find_slot(matrix_, r, grid_.u_unknown(i, j - 1))};
    }
  }
  v_slots_.resize(static_cast<std::size_t>(grid_.nv()));
  for (int i = 2; i <= nx - 1; ++i) {
    for (int j = 3; j <= ny - 1; ++j) {
      const int r = grid_.v_unknown(i, j);
      v_slots_[r - grid_.nu()] = {
          find_slot(matrix_, r, r), find_slot(matrix_, r, grid_.v_unknown(i + 1, j)),
          find_slot(matrix_, r, grid_.v_unknown(i - 1, j)), find_slot(matrix_, r, grid_.v_unknown(i, j + 1)),
          find_slot(matrix_, r, grid_.v_unknown(i, j - 1))};
    }
  }
}

void Discretization::assemble(std::span<const double> u, std::span<const double> v,
                              std::span<const double> u_time, std::span<const double> v_time,
                              bool with_time_term, const TurbineCommands& commands) {
  update_mixing_length(u, v);
  const int nx = grid_.nx();
  const int ny = grid_.ny();
  const double dx = grid_.dx();
  const double dy = grid_.dy();
  const double rho = params_.rho;
  const double hy = 0.5 * rho * dy;  // face mass flux per unit velocity, x faces
  const double hx = 0.5 * rho * dx;  // y faces
  const double m = with_time_term ? m_ : 0.0;
  const double tu = rho * dx / (dy * dy);  // mixing-length diffusion scale of the u equation
  const double tv = rho * dy / (dx * dx);  // of the v equation
  double* val = matrix_.valuePtr();
  const auto& lm = mixing_length_;
  auto U = [&](int i, int j) { return u[(i - 1) * ny + (j - 1)]; };
  auto V = [&](int i, int j) { return v[(i - 1) * ny + (j - 1)]; };

  // u momentum (spec §2.1–2.7).
  for (int i = 3; i <= nx - 1; ++i) {
    for (int j = 2; j <= ny - 1; ++j) {
      const int r = grid_.u_unknown(i, j);
      const double fe = hy * (U(i + 1, j) + U(i, j));
      const double fw = hy * (U(i, j) + U(i - 1, j));
      const double fn = hx * (V(i, j + 1) + V(i - 1, j + 1));
      const double fs = hx * (V(i, j) + V(i - 1, j));
      const double l = lm[(i - 1) * ny + (j - 1)];
      const double t = l * l * tu;
      double ae = std::max(-fe, 0.0);
      double aw = std::max(fw, 0.0);
      double an = std::max(-fn, 0.0) + t * std::abs(U(i, j + 1) - U(i, j));
      double as = std::max(fs, 0.0) + t * std::abs(U(i + 1, j - 1) - U(i + 1, j));  // i+1: WFSim's shift
      double ap = ae + aw + an + as + (fe - fw + fn - fs) + m;
      double b = m * u_time[(i - 1) * ny + (j - 1)];
      if (i == nx - 1) ap -= ae;  // zero-gradient outflow
      if (j == ny - 1) ap -= an;  // zero-gradient lateral
      if (j == 2) ap -= as;
      if (i == 3) b += aw * U(2, j);  // Dirichlet inflow
      const RowSlots& s = u_slots_[r];
      val[s.p] = ap;
      if (s.e >= 0) val[s.e] = -ae;
      if (s.w >= 0) val[s.w] = -aw;
      if (s.n >= 0) val[s.n] = -an;
      if (s.s >= 0) val[s.s] = -as;
      rhs_[r] = b;
    }
  }
  // v momentum.
  const int nu = grid_.nu();
  for (int i = 2; i <= nx - 1; ++i) {
    for (int j = 3; j <= ny - 1; ++j) {
      const int r = grid_.v_unknown(i, j);
      const double fe = hy * (U(i + 1, j) + U(i + 1, j - 1));
      const double fw = hy * (U(i, j) + U(i, j - 1));
      const double fn = hx * (V(i, j) + V(i, j + 1));
      const double fs = hx * (V(i, j - 1) + V(i, j));
      const double l = lm[(i - 1) * ny + (j - 1)];
      const double t = l * l * tv;
      double ae = std::max(-fe, 0.0) + t * std::abs(V(i + 1, j) - V(i, j));
      double aw = std::max(fw, 0.0) + t * std::abs(V(i - 1, j) - V(i, j));
      double an = std::max(-fn, 0.0);
      double as = std::max(fs, 0.0);
      double ap = ae + aw + an + as + (fe - fw + fn - fs) + m;
      double b = m * v_time[(i - 1) * ny + (j - 1)];
      if (i == nx - 1) ap -= ae;
      if (j == ny - 1) ap -= an;
      if (j == 3) ap -= as;
      if (i == 2) b += aw * V(1, j);
      const RowSlots& s = v_slots_[r - nu];
      val[s.p] = ap;
      if (s.e >= 0) val[s.e] = -ae;
      if (s.w >= 0) val[s.w] = -aw;
      if (s.n >= 0) val[s.n] = -an;
      if (s.s >= 0) val[s.s] = -as;
      rhs_[r] = b;
    }
  }
  // Continuity: bc = -Δy u[2][J] on the first pressure column (spec §2.9).
  for (int i = 2; i <= nx - 1; ++i) {
    for (int j = 2; j <= ny - 1; ++j) {
      const int r = grid_.p_unknown(i, j);
      if (r >= 0) rhs_[r] = (i == 2) ? -dy * U(2, j) : 0.0;
    }
  }
  add_turbine_sources(u, v, commands);
}

void Discretization::update_mixing_length(std::span<const double> u, std::span<const double> v) {
  const int c = grid_.field(1, 1);  // the inflow corner (spec §10: never overwritten by a ghost update)
  const double theta = mixing_length_angle(u[c], v[c]);
  if (theta == mixing_length_angle_) return;
  mixing_length_angle_ = theta;
  mixing_length_ = mixing_length_field(grid_, params_, theta);
}

void Discretization::add_turbine_sources(std::span<const double> u, std::span<const double> v,
                                         const TurbineCommands& commands) {
  for (int r : source_rows_) source_[r] = 0.0;
  const double phi_in = rotors_.empty() ? 0.0 : inflow_angle(grid_, u, v);
  const double dy = grid_.dy();
  for (std::size_t t = 0; t < rotors_.size(); ++t) {
    const RotorCells& c = rotors_[t];
    const std::span<double> thrust(thrust_.data(), static_cast<std::size_t>(c.count()));
    evaluate_rotor(grid_, u, v, c, commands.ct_prime[t], commands.yaw[t], actuators_[t], thrust);
    const double dir = phi_in + commands.yaw[t];
    const double cx = std::cos(dir);
    const double sy = std::sin(dir);
    // A later turbine overwrites (does not add to) shared cells (spec §1.5).
    for (int j = c.j_lo; j <= c.j_hi; ++j)
      source_[grid_.u_unknown(c.column, j)] = -thrust[j - c.j_lo] * cx * dy;
    // Lateral force from the second rotor row on, on three v columns, scaled by Δy (spec §4.2).
    for (int i = c.column; i <= c.column + 2; ++i)
      for (int j = c.j_lo + 1; j <= c.j_hi; ++j)
        source_[grid_.v_unknown(i, j)] = thrust[j - c.j_lo] * sy * dy;
  }
  for (int r : source_rows_) rhs_[r] += source_[r];
}

}  // namespace wflab::model
