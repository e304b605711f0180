#include "wflab/model/linearization.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "wflab/core/assert.hpp"
#include "wflab/core/error.hpp"
#include "wflab/model/mixing_length.hpp"
#include "wflab/model/turbine.hpp"
#include "wflab/model/wind_farm_model.hpp"

namespace wflab::model {

namespace {
using solver::SparseMatrix;
using Triplet = Eigen::Triplet<double, int>;

// Derivatives at the kinks, the documented convention: max(x, 0)' = [x > 0], |x|' = sign(x), sign(0) = 0.
double step_of(double x) { return x > 0.0 ? 1.0 : 0.0; }
double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

int find_slot(const SparseMatrix& m, int row, int col) {
  const int* begin = m.innerIndexPtr() + m.outerIndexPtr()[col];
  const int* end = m.innerIndexPtr() + m.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  WFLAB_DEMAND(it != end && *it == row);
  return static_cast<int>(it - m.innerIndexPtr());
}

void append_pattern(const SparseMatrix& m, std::vector<Triplet>& t) {
  for (int c = 0; c < m.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(m, c); it; ++it)
      t.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), 0.0);
}

// Slot in `target` of every stored entry of `m`, in m's storage order.
std::vector<int> slot_map(const SparseMatrix& m, const SparseMatrix& target) {
  std::vector<int> map;
  map.reserve(static_cast<std::size_t>(m.nonZeros()));
  for (int c = 0; c < m.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(m, c); it; ++it)
      map.push_back(find_slot(target, static_cast<int>(it.row()), static_cast<int>(it.col())));
  return map;
}

SparseMatrix union_pattern(int n, const std::vector<const SparseMatrix*>& parts) {
  std::vector<Triplet> t;
  for (const SparseMatrix* p : parts) append_pattern(*p, t);
  SparseMatrix m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  m.makeCompressed();
  return m;
}

// target += sign * source through a slot map.
void add_mapped(const SparseMatrix& source, const std::vector<int>& map, double sign, SparseMatrix& target) {
  const double* s = source.valuePtr();
  double* t = target.valuePtr();
  for (std::size_t k = 0; k < map.size(); ++k) t[map[k]] += sign * s[k];
}
}  // namespace

/// Records the (row, col) of every contribution; finish() builds the pattern and the tape.
class Linearization::PatternSink {
 public:
  void operator()(int row, int col, double /*value*/) {
    rows_.push_back(row);
    cols_.push_back(col);
  }
  [[nodiscard]] TapedMatrix finish(int n_rows, int n_cols) const {
    std::vector<Triplet> t;
    t.reserve(rows_.size());
    for (std::size_t k = 0; k < rows_.size(); ++k) t.emplace_back(rows_[k], cols_[k], 0.0);
    TapedMatrix m;
    m.matrix.resize(n_rows, n_cols);
    m.matrix.setFromTriplets(t.begin(), t.end());
    m.matrix.makeCompressed();
    m.slots.resize(rows_.size());
    for (std::size_t k = 0; k < rows_.size(); ++k) m.slots[k] = find_slot(m.matrix, rows_[k], cols_[k]);
    return m;
  }

 private:
  std::vector<int> rows_;
  std::vector<int> cols_;
};

/// Zeroes the values of a taped matrix and adds the contributions to the recorded slots, in
/// order. The emitting code is the same for both sinks and its sequence of contributions depends
/// only on the geometry, never on the values, so the tape stays valid.
class Linearization::ValueSink {
 public:
  explicit ValueSink(TapedMatrix& m) : m_(m) {
    std::fill(m.matrix.valuePtr(), m.matrix.valuePtr() + m.matrix.nonZeros(), 0.0);
  }
  ValueSink(const ValueSink&) = delete;
  ValueSink& operator=(const ValueSink&) = delete;
  ~ValueSink() { WFLAB_DEMAND(next_ == m_.slots.size()); }
  void operator()([[maybe_unused]] int row, [[maybe_unused]] int col, double value) {
    WFLAB_ASSERT(next_ < m_.slots.size());
    const int slot = m_.slots[next_++];
    WFLAB_ASSERT(m_.matrix.innerIndexPtr()[slot] == row);
    WFLAB_ASSERT(m_.matrix.outerIndexPtr()[col] <= slot && slot < m_.matrix.outerIndexPtr()[col + 1]);
    m_.matrix.valuePtr()[slot] += value;
  }

 private:
  TapedMatrix& m_;
  std::size_t next_ = 0;
};

Linearization::Linearization(const WindFarmModel& model, const DerivativeTerms& terms)
    : Linearization(model.grid(), model.params(), model.rotors(), terms) {}

Linearization::~Linearization() = default;

Linearization::Linearization(const Grid& grid, const ModelParams& params, std::vector<RotorCells> rotors,
                             const DerivativeTerms& terms)
    : grid_(grid),
      params_(params),
      rotors_(std::move(rotors)),
      terms_(terms),
      disc_(grid_, params_, rotors_),
      u_source_(static_cast<std::size_t>(grid.field_size()), -1),
      v_source_(static_cast<std::size_t>(grid.field_size()), -1),
      power_input_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rotors_.size()),
                                         2 * static_cast<Eigen::Index>(rotors_.size()))),
      thrust_input_(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rotors_.size()),
                                          2 * static_cast<Eigen::Index>(rotors_.size()))) {
  const int nx = grid_.nx();
  const int ny = grid_.ny();
  const int n = grid_.n();
  const int nvel = grid_.nu() + grid_.nv();
  const int nt = num_turbines();

  // Cells whose mixing-length terms are in the patterns: where l != 0 for the case's inflow and,
  // if the inflow schedule turns the direction (spec §10: l is then rebuilt), every cell that l
  // can reach for any direction (within d_upper and half a rotor of a turbine, plus the 3x3
  // kernel's reach). Without a turning schedule the patterns are exactly those of l's support.
  {
    const auto& lm0 = disc_.mixing_length();
    lm_mask_.assign(lm0.size(), 0);
    for (std::size_t f = 0; f < lm0.size(); ++f) lm_mask_[f] = lm0[f] != 0.0;
    const double angle0 = mixing_length_angle(params_.u_inf, params_.v_inf);
    bool turning = params_.any_inflow_direction;
    for (const auto& p : params_.inflow_schedule.points) turning = turning || mixing_length_angle(p.u, p.v) != angle0;
    if (turning) {
      const double reach = std::hypot(params_.d_upper, params_.max_diameter() / 2) + std::hypot(grid_.dx(), grid_.dy());
      for (int i = 1; i <= nx; ++i)
        for (int j = 1; j <= ny; ++j)
          for (const auto& t : params_.turbines)
            if (std::hypot(grid_.x_mid(i) - t.x, grid_.y(j) - t.y) < reach) lm_mask_[static_cast<std::size_t>(grid_.field(i, j))] = 1;
    }
  }

  // Which unknown each field value is (spec §1.3) or copies through the ghost update (spec
  // §5.4): u[i][1], u[i][Ny] copy the rows 2, Ny-1 for i >= 3 and u[Nx][·] copies u[Nx-1][·];
  // v[I][1], v[I][2] copy row 3 and v[I][Ny] row Ny-1 for I >= 2, v[Nx][·] copies v[Nx-1][·].
  // u at i = 1, 2 and v at I = 1 are inflow constants.
  for (int i = 1; i <= nx; ++i) {
    for (int j = 1; j <= ny; ++j) {
      if (i >= 3) u_source_[grid_.field(i, j)] = grid_.u_unknown(std::min(i, nx - 1), std::clamp(j, 2, ny - 1));
      if (i >= 2) v_source_[grid_.field(i, j)] = grid_.v_unknown(std::min(i, nx - 1), std::clamp(j, 3, ny - 1));
    }
  }

  // Forcing rows and their owners; a later turbine overwrites shared cells (spec §1.5).
  std::vector<int> owner(static_cast<std::size_t>(nvel), -1);
  auto own = [&](Source s) {
    WFLAB_DEMAND(s.row >= 0);
    int& o = owner[static_cast<std::size_t>(s.row)];
    if (o >= 0) {
      sources_[static_cast<std::size_t>(o)] = s;
    } else {
      o = static_cast<int>(sources_.size());
      sources_.push_back(s);
    }
  };
  for (int t = 0; t < nt; ++t) {
    const RotorCells& c = rotors_[static_cast<std::size_t>(t)];
    for (int j = c.j_lo; j <= c.j_hi; ++j) own({grid_.u_unknown(c.column, j), t, j, false});
    for (int i = c.column; i <= c.column + 2; ++i)
      for (int j = c.j_lo + 1; j <= c.j_hi; ++j) own({grid_.v_unknown(i, j), t, j, true});
  }

  // Patterns: one emission with arbitrary values records every contribution's position.
  FlowState s;
  s.nx = nx;
  s.ny = ny;
  s.u.assign(static_cast<std::size_t>(grid_.field_size()), params_.u_inf);
  s.v.assign(s.u.size(), params_.v_inf);
  s.p.assign(s.u.size(), params_.p_init);
  s.x = Eigen::VectorXd::Zero(n);
  const auto q = TurbineCommands::uniform(rotors_.size(), 2.0, 0.0);
  {
    PatternSink sink;
    emit_convective(sink, s, s.x);
    je_ = sink.finish(n, n);
  }
  {
    PatternSink sink;
    emit_rhs(sink, s, q);
    db_ = sink.finish(n, n);
  }
  {
    PatternSink sink;
    emit_input(sink, s, q);
    input_ = sink.finish(n, 2 * nt);
  }
  {
    PatternSink sink;
    emit_power(sink, s, q);
    power_ = sink.finish(nt, n);
  }
  {
    PatternSink sink;
    emit_thrust(sink, s, q);
    thrust_ = sink.finish(nt, n);
  }

  std::vector<Triplet> diag;
  for (int r = 0; r < nvel; ++r) diag.emplace_back(r, r, disc_.time_coefficient());
  time_matrix_.resize(n, n);
  time_matrix_.setFromTriplets(diag.begin(), diag.end());
  time_matrix_.makeCompressed();

  state_matrix_.matrix = union_pattern(n, {&time_matrix_, &db_.matrix, &je_.matrix});
  state_matrix_.from_base = slot_map(time_matrix_, state_matrix_.matrix);
  state_matrix_.from_db = slot_map(db_.matrix, state_matrix_.matrix);
  state_matrix_.from_je = slot_map(je_.matrix, state_matrix_.matrix);

  const SparseMatrix& e = disc_.matrix();  // its pattern is fixed at construction
  steady_.matrix = union_pattern(n, {&e, &db_.matrix, &je_.matrix});
  steady_.from_base = slot_map(e, steady_.matrix);
  steady_.from_db = slot_map(db_.matrix, steady_.matrix);
  steady_.from_je = slot_map(je_.matrix, steady_.matrix);
}

void Linearization::update_mixing_length(const FlowState& at) {
  disc_.update_mixing_length(at.u, at.v);  // the inflow direction of `at` (spec §10)
  const auto& lm = disc_.mixing_length();
  for (std::size_t f = 0; f < lm.size(); ++f) {
    if (lm[f] != 0.0 && !lm_mask_[f])
      throw ConfigError("inflow direction", std::to_string(std::atan2(at.v[static_cast<std::size_t>(grid_.field(1, 1))],
                                                                      at.u[static_cast<std::size_t>(grid_.field(1, 1))]) *
                                                           180.0 / 3.14159265358979323846) + " deg",
                        "a direction of the case's inflow or its inflow.schedule (a linearisation's patterns cover the "
                        "mixing length of those directions only)");
  }
}

void Linearization::check_point(const FlowState& at, const TurbineCommands& commands) const {
  WFLAB_DEMAND(at.u.size() == static_cast<std::size_t>(grid_.field_size()));
  WFLAB_DEMAND(at.v.size() == at.u.size());
  WFLAB_DEMAND(commands.ct_prime.size() == rotors_.size() && commands.yaw.size() == rotors_.size());
}

// J_E(X; Y). Row r of E(X) Y, after the boundary modifications of spec §2.6, is
//   Σ_{k ∈ E,W,N,S} w_k a_k(X) + y_r (F_e − F_w + F_n − F_s) + m y_r + (constant pressure terms),
// with w_k = y_r − y_k for a neighbour that is an unknown, w_k = 0 for a dropped neighbour whose
// coefficient is also subtracted from a_P (outflow, lateral), and w_W = y_r for the inflow
// neighbour (dropped from the matrix but kept in a_P; its a_W u[2][J] goes to b).
// a_E = max(−F_e, 0) (+ T_e), a_W = max(F_w, 0) (+ T_w), … (spec §2.2–2.3), F linear in the fields.
template <class Sink>
void Linearization::emit_convective(Sink& sink, const FlowState& at, const Eigen::VectorXd& y) const {
  const int nx = grid_.nx();
  const int ny = grid_.ny();
  const double rho = params_.rho;
  const double hy = 0.5 * rho * grid_.dy();  // d F / d (velocity) on x faces
  const double hx = 0.5 * rho * grid_.dx();  // on y faces
  const double tu = rho * grid_.dx() / (grid_.dy() * grid_.dy());
  const double tv = rho * grid_.dy() / (grid_.dx() * grid_.dx());
  const auto& lm = disc_.mixing_length();
  auto U = [&](int i, int j) { return at.u[static_cast<std::size_t>(grid_.field(i, j))]; };
  auto V = [&](int i, int j) { return at.v[static_cast<std::size_t>(grid_.field(i, j))]; };
  auto du = [&](int row, int i, int j, double c) {
    if (const int col = u_source_[static_cast<std::size_t>(grid_.field(i, j))]; col >= 0) sink(row, col, c);
  };
  auto dv = [&](int row, int i, int j, double c) {
    if (const int col = v_source_[static_cast<std::size_t>(grid_.field(i, j))]; col >= 0) sink(row, col, c);
  };
  auto yk = [&](int k) { return k >= 0 ? y[k] : 0.0; };
  // A dropped term keeps its entries (the tape), with value 0.
  const double keep_lm = terms_.mixing_length_gradient ? 1.0 : 0.0;

  for (int i = 3; i <= nx - 1; ++i) {
    for (int j = 2; j <= ny - 1; ++j) {
      const int r = grid_.u_unknown(i, j);
      const int e = grid_.u_unknown(i + 1, j);
      const int n = grid_.u_unknown(i, j + 1);
      const int s = grid_.u_unknown(i, j - 1);
      const double yr = y[r];
      const double we = e >= 0 ? yr - y[e] : 0.0;
      const double ww = yr - yk(grid_.u_unknown(i - 1, j));
      const double wn = n >= 0 ? yr - y[n] : 0.0;
      const double ws = s >= 0 ? yr - y[s] : 0.0;
      const double fe = hy * (U(i + 1, j) + U(i, j));
      const double fw = hy * (U(i, j) + U(i - 1, j));
      const double fn = hx * (V(i, j + 1) + V(i - 1, j + 1));
      const double fs = hx * (V(i, j) + V(i - 1, j));
      // Coefficients of dF_e, dF_w, dF_n, dF_s: central flux term plus the upwind coefficient.
      const double ce = hy * (yr - we * step_of(-fe));
      const double cw = hy * (-yr + ww * step_of(fw));
      const double cn = hx * (yr - wn * step_of(-fn));
      const double cs = hx * (-yr + ws * step_of(fs));
      du(r, i + 1, j, ce);
      du(r, i, j, ce);
      du(r, i, j, cw);
      du(r, i - 1, j, cw);
      dv(r, i, j + 1, cn);
      dv(r, i - 1, j + 1, cn);
      dv(r, i, j, cs);
      dv(r, i - 1, j, cs);
      // Mixing length: T_n = t |u[i][J+1] − u[i][J]|, T_s = t |u[i+1][J−1] − u[i+1][J]| (i+1 shift).
      if (!lm_mask_[static_cast<std::size_t>(grid_.field(i, j))]) continue;
      const double l = lm[static_cast<std::size_t>(grid_.field(i, j))];
      const double t = keep_lm * l * l * tu;
      if (n >= 0) {
        const double c = wn * t * sign_of(U(i, j + 1) - U(i, j));
        du(r, i, j + 1, c);
        du(r, i, j, -c);
      }
      if (s >= 0) {
        const double c = ws * t * sign_of(U(i + 1, j - 1) - U(i + 1, j));
        du(r, i + 1, j - 1, c);
        du(r, i + 1, j, -c);
      }
    }
  }
  for (int i = 2; i <= nx - 1; ++i) {
    for (int j = 3; j <= ny - 1; ++j) {
      const int r = grid_.v_unknown(i, j);
      const int e = grid_.v_unknown(i + 1, j);
      const int n = grid_.v_unknown(i, j + 1);
      const int s = grid_.v_unknown(i, j - 1);
      const double yr = y[r];
      const double we = e >= 0 ? yr - y[e] : 0.0;
      const double ww = yr - yk(grid_.v_unknown(i - 1, j));
      const double wn = n >= 0 ? yr - y[n] : 0.0;
      const double ws = s >= 0 ? yr - y[s] : 0.0;
      const double fe = hy * (U(i + 1, j) + U(i + 1, j - 1));
      const double fw = hy * (U(i, j) + U(i, j - 1));
      const double fn = hx * (V(i, j) + V(i, j + 1));
      const double fs = hx * (V(i, j - 1) + V(i, j));
      const double ce = hy * (yr - we * step_of(-fe));
      const double cw = hy * (-yr + ww * step_of(fw));
      const double cn = hx * (yr - wn * step_of(-fn));
      const double cs = hx * (-yr + ws * step_of(fs));
      du(r, i + 1, j, ce);
      du(r, i + 1, j - 1, ce);
      du(r, i, j, cw);
      du(r, i, j - 1, cw);
      dv(r, i, j, cn);
      dv(r, i, j + 1, cn);
      dv(r, i, j - 1, cs);
      dv(r, i, j, cs);
      // Mixing length: T_e = t |v[I+1][j] − v[I][j]|, T_w = t |v[I−1][j] − v[I][j]|.
      if (!lm_mask_[static_cast<std::size_t>(grid_.field(i, j))]) continue;
      const double l = lm[static_cast<std::size_t>(grid_.field(i, j))];
      const double t = keep_lm * l * l * tv;
      if (e >= 0) {
        const double c = we * t * sign_of(V(i + 1, j) - V(i, j));
        dv(r, i + 1, j, c);
        dv(r, i, j, -c);
      }
      const double c = ww * t * sign_of(V(i - 1, j) - V(i, j));
      dv(r, i - 1, j, c);
      dv(r, i, j, -c);
    }
  }
}

// ∂b/∂X: inflow terms a_W u[2][J] (u rows at i = 3), a_W v[1][j] (v rows at I = 2) (spec §2.6)
// and the turbine sources (spec §4.2) S_x = −f cos(φ_in + γ) Δy, S_y = f sin(φ_in + γ) Δy with
// f = c_f ½ρ C'_T cos²γ (ū² + v̄²), v̄ = ½(v[i_t][J] + v[i_t][J+1]).
template <class Sink>
void Linearization::emit_rhs(Sink& sink, const FlowState& at, const TurbineCommands& commands) const {
  const int ny = grid_.ny();
  const double rho = params_.rho;
  const double hy = 0.5 * rho * grid_.dy();
  const double tv = rho * grid_.dy() / (grid_.dx() * grid_.dx());
  const auto& lm = disc_.mixing_length();
  auto U = [&](int i, int j) { return at.u[static_cast<std::size_t>(grid_.field(i, j))]; };
  auto V = [&](int i, int j) { return at.v[static_cast<std::size_t>(grid_.field(i, j))]; };
  auto du = [&](int row, int i, int j, double c) {
    if (const int col = u_source_[static_cast<std::size_t>(grid_.field(i, j))]; col >= 0) sink(row, col, c);
  };
  auto dv = [&](int row, int i, int j, double c) {
    if (const int col = v_source_[static_cast<std::size_t>(grid_.field(i, j))]; col >= 0) sink(row, col, c);
  };

  for (int j = 2; j <= ny - 1; ++j) {  // u rows, i = 3: a_W = max(F_w, 0), F_w = hy (u[3][J] + u[2][J])
    const int r = grid_.u_unknown(3, j);
    const double fw = hy * (U(3, j) + U(2, j));
    const double c = U(2, j) * hy * step_of(fw);
    du(r, 3, j, c);
    du(r, 2, j, c);  // an inflow constant: no entry, kept for the form of the derivative
  }
  const double keep_lm = terms_.mixing_length_gradient ? 1.0 : 0.0;  // a dropped term keeps its entries, 0
  for (int j = 3; j <= ny - 1; ++j) {  // v rows, I = 2: a_W = max(F_w, 0) + T_w
    const int r = grid_.v_unknown(2, j);
    const double fw = hy * (U(2, j) + U(2, j - 1));
    const double c = V(1, j) * hy * step_of(fw);
    du(r, 2, j, c);
    du(r, 2, j - 1, c);
    if (!lm_mask_[static_cast<std::size_t>(grid_.field(2, j))]) continue;
    const double l = lm[static_cast<std::size_t>(grid_.field(2, j))];
    const double t = l * l * tv;
    const double ct = keep_lm * V(1, j) * t * sign_of(V(1, j) - V(2, j));
    dv(r, 1, j, ct);
    dv(r, 2, j, -ct);
  }
  if (rotors_.empty()) return;
  const double phi_in = inflow_angle(grid_, at.u, at.v);
  const double dy = grid_.dy();
  for (const Source& s : sources_) {
    const auto t = static_cast<std::size_t>(s.turbine);
    const ActuatorParams& a = disc_.actuator(t);
    const RotorCells& c = rotors_[t];
    const double cos_yaw = std::cos(commands.yaw[t]);
    const double g = a.force_scale * 0.5 * a.rho * commands.ct_prime[t] * cos_yaw * cos_yaw;
    const double dir = phi_in + commands.yaw[t];
    const double factor = s.lateral ? std::sin(dir) * dy : -std::cos(dir) * dy;
    const double ub = U(c.column, s.j);
    const double vb = 0.5 * (V(c.column, s.j) + V(c.column, s.j + 1));
    const double keep_du = !s.lateral || terms_.forcing_y_streamwise_velocity ? 1.0 : 0.0;
    const double keep_dv = s.lateral || terms_.forcing_x_lateral_velocity ? 1.0 : 0.0;
    du(s.row, c.column, s.j, keep_du * factor * 2.0 * g * ub);
    dv(s.row, c.column, s.j, keep_dv * factor * g * vb);
    dv(s.row, c.column, s.j + 1, keep_dv * factor * g * vb);
  }
}

// B = ∂b/∂q: S = ±c_f ½ρ C'_T cos²γ U² trig(φ_in + γ) Δy is linear in C'_T; per radian of yaw
// d[cos²γ cos(φ+γ)] = −2 cosγ sinγ cos(φ+γ) − cos²γ sin(φ+γ), d[cos²γ sin(φ+γ)] likewise.
template <class Sink>
void Linearization::emit_input(Sink& sink, const FlowState& at, const TurbineCommands& commands) const {
  if (rotors_.empty()) return;
  const int nt = num_turbines();
  const double phi_in = inflow_angle(grid_, at.u, at.v);
  const double dy = grid_.dy();
  auto U = [&](int i, int j) { return at.u[static_cast<std::size_t>(grid_.field(i, j))]; };
  auto V = [&](int i, int j) { return at.v[static_cast<std::size_t>(grid_.field(i, j))]; };
  for (const Source& s : sources_) {
    const auto t = static_cast<std::size_t>(s.turbine);
    const ActuatorParams& a = disc_.actuator(t);
    const RotorCells& c = rotors_[t];
    const double ub = U(c.column, s.j);
    const double vb = 0.5 * (V(c.column, s.j) + V(c.column, s.j + 1));
    const double k = a.force_scale * 0.5 * a.rho * (ub * ub + vb * vb) * dy;
    const double yaw = commands.yaw[t];
    const double cg = std::cos(yaw);
    const double sg = std::sin(yaw);
    const double dir = phi_in + yaw;
    const double cd = std::cos(dir);
    const double sd = std::sin(dir);
    // S_x = −k C'_T cos²γ cos(dir), S_y = +k C'_T cos²γ sin(dir).
    const double shape = s.lateral ? cg * cg * sd : -cg * cg * cd;
    const double dshape = s.lateral ? -2.0 * cg * sg * sd + cg * cg * cd : 2.0 * cg * sg * cd + cg * cg * sd;
    sink(s.row, s.turbine, k * shape);
    sink(s.row, nt + s.turbine, k * commands.ct_prime[t] * dshape);
  }
}

// C = ∂P/∂X with P_t = c_p ½ρA C'_T (1/n_t) Σ_J cos³γ U_J³, U_J = sqrt(ū² + v̄²):
// The state Jacobian of a rotor output that sums a law of the rotor-cell velocities: for each
// turbine t the factor k = factor(t), for each of its cells J the derivatives (∂/∂ū_J, ∂/∂v̄_J ·
// ½) = cell(k, ū_J, v̄_J), the second on each of the two v faces of v̄_J = ½(v[i_t][J] + v[i_t][J+1]).
template <class Sink, class Factor, class Cell>
void Linearization::emit_rotor_output(Sink& sink, const FlowState& at, Factor factor, Cell cell) const {
  auto U = [&](int i, int j) { return at.u[static_cast<std::size_t>(grid_.field(i, j))]; };
  auto V = [&](int i, int j) { return at.v[static_cast<std::size_t>(grid_.field(i, j))]; };
  auto du = [&](int row, int i, int j, double c) {
    if (const int col = u_source_[static_cast<std::size_t>(grid_.field(i, j))]; col >= 0) sink(row, col, c);
  };
  auto dv = [&](int row, int i, int j, double c) {
    if (const int col = v_source_[static_cast<std::size_t>(grid_.field(i, j))]; col >= 0) sink(row, col, c);
  };
  for (int t = 0; t < num_turbines(); ++t) {
    const RotorCells& c = rotors_[static_cast<std::size_t>(t)];
    const double k = factor(t);
    for (int j = c.j_lo; j <= c.j_hi; ++j) {
      const double ub = U(c.column, j);
      const double vb = 0.5 * (V(c.column, j) + V(c.column, j + 1));
      const auto [d_u, d_v_face] = cell(k, ub, vb);
      du(t, c.column, j, d_u);
      dv(t, c.column, j, d_v_face);
      dv(t, c.column, j + 1, d_v_face);
    }
  }
}

// ∂P/∂ū_J = c_p ½ρA C'_T (1/n_t) 3 cos³γ U_J ū_J, and ½ of ∂P/∂v̄_J on each of the two v faces.
template <class Sink>
void Linearization::emit_power(Sink& sink, const FlowState& at, const TurbineCommands& commands) const {
  const auto factor = [&](int t) {
    const auto tt = static_cast<std::size_t>(t);
    const ActuatorParams& a = disc_.actuator(tt);
    const double cos_yaw = std::cos(commands.yaw[tt]);
    return a.power_scale * 0.5 * a.rho * a.area() * commands.ct_prime[tt] * 3.0 * cos_yaw * cos_yaw * cos_yaw /
           rotors_[tt].count();
  };
  emit_rotor_output(sink, at, factor, [](double k, double ub, double vb) {
    const double speed = std::sqrt(ub * ub + vb * vb);
    return std::pair{k * speed * ub, 0.5 * k * speed * vb};
  });
}

// ∂F_t/∂X: F_t = k Σ_J (ū_J² + v̄_J²), k = c_f ½ρA C'_T cos²γ_t / n_t, v̄_J = ½(v[i_t][J] + v[i_t][J+1]).
template <class Sink>
void Linearization::emit_thrust(Sink& sink, const FlowState& at, const TurbineCommands& commands) const {
  const auto factor = [&](int t) {
    const auto tt = static_cast<std::size_t>(t);
    const ActuatorParams& a = disc_.actuator(tt);
    const double cos_yaw = std::cos(commands.yaw[tt]);
    return a.force_scale * 0.5 * a.rho * a.area() * commands.ct_prime[tt] * cos_yaw * cos_yaw / rotors_[tt].count();
  };
  emit_rotor_output(sink, at, factor, [](double k, double ub, double vb) { return std::pair{2.0 * k * ub, k * vb}; });
}

void Linearization::assemble_thrust_jacobians(const FlowState& at, const TurbineCommands& commands) {
  check_point(at, commands);
  {
    ValueSink sink(thrust_);
    emit_thrust(sink, at, commands);
  }
  const int nt = num_turbines();
  for (int t = 0; t < nt; ++t) {
    const auto tt = static_cast<std::size_t>(t);
    const RotorCells& c = rotors_[tt];
    double sum_u2 = 0.0;  // Σ_J U_J²
    for (int j = c.j_lo; j <= c.j_hi; ++j) {
      const double ub = at.u[static_cast<std::size_t>(grid_.field(c.column, j))];
      const double vb = 0.5 * (at.v[static_cast<std::size_t>(grid_.field(c.column, j))] +
                               at.v[static_cast<std::size_t>(grid_.field(c.column, j + 1))]);
      sum_u2 += ub * ub + vb * vb;
    }
    const ActuatorParams& a = disc_.actuator(tt);
    const double k = a.force_scale * 0.5 * a.rho * a.area() * sum_u2 / c.count();
    const double cg = std::cos(commands.yaw[tt]);
    const double sg = std::sin(commands.yaw[tt]);
    thrust_input_(t, t) = k * cg * cg;                                      // F / C'_T
    thrust_input_(t, nt + t) = -2.0 * k * commands.ct_prime[tt] * cg * sg;  // −2 tan γ F
  }
}

const SparseMatrix& Linearization::assemble_convective_jacobian(const FlowState& at, const Eigen::VectorXd& y) {
  WFLAB_DEMAND(at.u.size() == static_cast<std::size_t>(grid_.field_size()) && at.v.size() == at.u.size());
  WFLAB_DEMAND(y.size() == grid_.n());
  update_mixing_length(at);
  ValueSink sink(je_);
  emit_convective(sink, at, y);
  return je_.matrix;
}

const SparseMatrix& Linearization::assemble_rhs_jacobian(const FlowState& at, const TurbineCommands& commands) {
  check_point(at, commands);
  update_mixing_length(at);
  ValueSink sink(db_);
  emit_rhs(sink, at, commands);
  return db_.matrix;
}

const SparseMatrix& Linearization::assemble_input_matrix(const FlowState& at, const TurbineCommands& commands) {
  check_point(at, commands);
  ValueSink sink(input_);
  emit_input(sink, at, commands);
  return input_.matrix;
}

void Linearization::assemble_power_jacobians(const FlowState& at, const TurbineCommands& commands) {
  check_point(at, commands);
  {
    ValueSink sink(power_);
    emit_power(sink, at, commands);
  }
  const int nt = num_turbines();
  for (int t = 0; t < nt; ++t) {
    const auto tt = static_cast<std::size_t>(t);
    const RotorCells& c = rotors_[tt];
    double sum_u3 = 0.0;  // Σ_J U_J³
    for (int j = c.j_lo; j <= c.j_hi; ++j) {
      const double ub = at.u[static_cast<std::size_t>(grid_.field(c.column, j))];
      const double vb = 0.5 * (at.v[static_cast<std::size_t>(grid_.field(c.column, j))] +
                               at.v[static_cast<std::size_t>(grid_.field(c.column, j + 1))]);
      const double speed = std::sqrt(ub * ub + vb * vb);
      sum_u3 += speed * speed * speed;
    }
    const ActuatorParams& a = disc_.actuator(tt);
    const double k = a.power_scale * 0.5 * a.rho * a.area() * sum_u3 / c.count();
    const double cg = std::cos(commands.yaw[tt]);
    const double sg = std::sin(commands.yaw[tt]);
    power_input_(t, t) = k * cg * cg * cg;                                      // P / C'_T
    power_input_(t, nt + t) = -3.0 * k * commands.ct_prime[tt] * cg * cg * sg;  // −3 tan γ P
  }
}

const SparseMatrix& Linearization::assemble_state_matrix(const FlowState& at, const TurbineCommands& commands,
                                                         const Eigen::VectorXd& y) {
  assemble_convective_jacobian(at, y);
  assemble_rhs_jacobian(at, commands);
  SparseMatrix& m = state_matrix_.matrix;
  std::fill(m.valuePtr(), m.valuePtr() + m.nonZeros(), 0.0);
  add_mapped(time_matrix_, state_matrix_.from_base, 1.0, m);
  add_mapped(db_.matrix, state_matrix_.from_db, 1.0, m);
  add_mapped(je_.matrix, state_matrix_.from_je, -1.0, m);
  return m;
}

const SparseMatrix& Linearization::assemble_steady_jacobian(const FlowState& at, const TurbineCommands& commands) {
  check_point(at, commands);
  // E(X) − A: the plant's matrix without the time term (m = 0 in a_P, spec §2.4–2.5).
  disc_.assemble(at.u, at.v, at.u, at.v, false, commands);
  assemble_convective_jacobian(at, at.x);
  assemble_rhs_jacobian(at, commands);
  SparseMatrix& m = steady_.matrix;
  std::fill(m.valuePtr(), m.valuePtr() + m.nonZeros(), 0.0);
  add_mapped(disc_.matrix(), steady_.from_base, 1.0, m);
  add_mapped(db_.matrix, steady_.from_db, -1.0, m);
  add_mapped(je_.matrix, steady_.from_je, 1.0, m);
  return m;
}

void Linearization::assemble_steady_linearization(const FlowState& at, const TurbineCommands& commands) {
  assemble_steady_jacobian(at, commands);
  assemble_input_matrix(at, commands);
  assemble_power_jacobians(at, commands);
}

}  // namespace wflab::model
