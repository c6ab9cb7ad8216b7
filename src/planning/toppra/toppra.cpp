#include "planning/toppra/toppra.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace apfsim::planning {
namespace {

constexpr double kHuge = 1e300;       // "no bound" on x
constexpr double kAlphaZero = 1e-12;  // |coefficient of u| below this: x-only constraint

// A constraint point strictly inside grid interval i, at s = s_i + delta.
// On the interval x(s) = x_i + 2 delta u exactly, so its constraints stay
// linear in (u_i, x_i).
struct ExtraPoint {
  double delta;
  Vec3 dq, ddq;
  double xv;  // velocity bound on x at this point
  bool accel;  // false: velocity constraint only
};

// The static half-planes of one stage (everything except the reach
// constraint x_{i+1} in [0, xmax_{i+1}]), normalised by |alpha| and split by
// its sign:
//   upper (alpha > 0):  u <= up_p - up_q x      lower (alpha < 0):  u >= lo_p - lo_q x
// Half-planes with alpha ~ 0 are x-only bounds, folded into x_hi together
// with the velocity bound at s_i. All right-hand sides are >= 0, hence
// up_p >= 0 >= lo_p: (u, x) = (0, 0) is feasible at every stage. One buffer
// is reused for all stages (no allocation once its capacity is reached).
struct Stage {
  std::vector<double> up_p, up_q, lo_p, lo_q;
  double x_hi = kHuge;

  void reserve(size_t n) {
    for (auto* v : {&up_p, &up_q, &lo_p, &lo_q}) v->reserve(n);
  }
  void begin(double xv) {
    up_p.clear(), up_q.clear(), lo_p.clear(), lo_q.clear();
    x_hi = xv;
  }
  // The pair  -a <= alpha u + beta x <= a  (a > 0): one division for both.
  void add_slab(double alpha, double beta, double a) {
    if (std::abs(alpha) > kAlphaZero) {
      const double inv = 1.0 / alpha;
      const double p = std::abs(a * inv), q = beta * inv, minus_p = -p;
      // Named values: push_back(const T&) always inlines; push_back(T&&) may not.
      up_p.push_back(p), up_q.push_back(q);
      lo_p.push_back(minus_p), lo_q.push_back(q);
    } else if (beta != 0.0) {
      x_hi = std::min(x_hi, a / std::abs(beta));
    }
  }
  // alpha u + x <= h with alpha > 0 (velocity bound inside the interval).
  void add_upper(double alpha, double h) {
    const double p = h / alpha, q = 1.0 / alpha;
    up_p.push_back(p), up_q.push_back(q);
  }
};

// q'_j u + q''_j (x + 2 delta u) in [-a_j, a_j] for j = x, y, z.
inline void add_accel_point(const Vec3& dq, const Vec3& ddq, double delta, const Vec3& a_max, Stage* st) {
  for (int j = 0; j < 3; ++j) st->add_slab(dq[j] + 2.0 * delta * ddq[j], ddq[j], a_max[j]);
}

// View of stage i with its reach constraint for the current xmax_{i+1}:
//   x + 2 ds u <= xmax_next:  u <= xmax_next / (2 ds) - x / (2 ds)
//   x + 2 ds u >= 0:          u >= 0 - x / (2 ds)
struct StageView {
  const double *up_p, *up_q, *lo_p, *lo_q;
  size_t nu, nl;
  double x_hi;
  double reach_p, reach_q;  // upper reach line; the lower one is (0, reach_q)

  // An active line u = p - q x.
  struct Line {
    double p, q;
  };
  // U(x) = min over the upper lines (reach included); *active gets the argmin.
  double upper_at(double x, Line* active) const {
    Line best_line{reach_p, reach_q};
    double best = reach_p - reach_q * x;
    for (size_t l = 0; l < nu; ++l) {
      const double val = up_p[l] - up_q[l] * x;
      if (val < best) best = val, best_line = {up_p[l], up_q[l]};
    }
    *active = best_line;
    return best;
  }
  // Lo(x) = max over the lower lines (reach included); *active gets the argmax.
  double lower_at(double x, Line* active) const {
    Line best_line{0.0, reach_q};
    double best = -reach_q * x;
    for (size_t k = 0; k < nl; ++k) {
      const double val = lo_p[k] - lo_q[k] * x;
      if (val > best) best = val, best_line = {lo_p[k], lo_q[k]};
    }
    *active = best_line;
    return best;
  }
};

inline StageView view(const Stage& st, double ds, double xmax_next) {
  StageView v;
  v.up_p = st.up_p.data(), v.up_q = st.up_q.data(), v.nu = st.up_p.size();
  v.lo_p = st.lo_p.data(), v.lo_q = st.lo_q.data(), v.nl = st.lo_p.size();
  v.x_hi = st.x_hi;
  v.reach_q = 1.0 / (2.0 * ds);
  v.reach_p = xmax_next * v.reach_q;
  return v;
}

// Reference solution of the stage LP: Fourier-Motzkin elimination of u.
// Every (lower k, upper l) pair gives (q_l - q_k) x <= p_l - p_k; the right
// side is >= 0, so only pairs with a positive coefficient bound x from
// above, and the smallest of those vertex abscissae is max x.
inline double controllable_xmax_pairs(const StageView& v) {
  double hi = v.x_hi;
  auto pair = [&hi](double pl, double ql, double pk, double qk) {
    const double c = ql - qk, r = pl - pk;
    if (c > 0.0 && r < hi * c) hi = r / c;
  };
  for (size_t l = 0; l <= v.nu; ++l) {
    const double pl = l < v.nu ? v.up_p[l] : v.reach_p, ql = l < v.nu ? v.up_q[l] : v.reach_q;
    for (size_t k = 0; k < v.nl; ++k) pair(pl, ql, v.lo_p[k], v.lo_q[k]);
    pair(pl, ql, 0.0, v.reach_q);
  }
  return std::max(hi, 0.0);
}

// Largest x of the stage's controllable set (the smallest is always 0).
// Exact active-set iteration on the gap g(x) = U(x) - Lo(x), a concave
// piecewise-linear function with g(0) >= 0: from the upper bound, jump to
// the crossing of the active upper and lower lines; by concavity every
// iterate stays >= the answer and the active pair changes, so it ends in a
// few steps at a vertex of the feasible polygon (the same vertex the
// pairwise elimination finds). Falls back to the pairwise form if it does
// not settle.
inline double controllable_xmax(const StageView& v) {
  double x = v.x_hi;
  for (int it = 0; it < 32; ++it) {
    StageView::Line up{}, lo{};
    const double U = v.upper_at(x, &up);
    const double Lo = v.lower_at(x, &lo);
    if (U - Lo >= -1e-12 * (std::abs(U) + std::abs(Lo) + 1e-300)) return std::max(x, 0.0);
    const double c = up.q - lo.q;  // -g'(x) on the active pieces, > 0
    if (!(c > 0.0)) break;
    const double x_next = (up.p - lo.p) / c;
    if (!(x_next < x)) break;
    x = std::max(x_next, 0.0);
    if (x == 0.0) return 0.0;
  }
  return controllable_xmax_pairs(v);
}

Status validate_limits(const AxisLimits& limits) {
  for (int j = 0; j < 3; ++j) {
    const double v = limits.v_max_mps[j];
    const double a = limits.a_max_mps2[j];
    if (!std::isfinite(v) || !(v > 0.0)) {
      return Status::Error(Status::Code::kInvalidInput, "plan_time_optimal: v_max_mps[" + std::to_string(j) +
                                                            "] must be finite and > 0, got " + std::to_string(v));
    }
    if (!std::isfinite(a) || !(a > 0.0)) {
      return Status::Error(Status::Code::kInvalidInput, "plan_time_optimal: a_max_mps2[" + std::to_string(j) +
                                                            "] must be finite and > 0, got " + std::to_string(a));
    }
  }
  return Status::Ok();
}

// Output pointer, path, limits and grid size of plan_time_optimal.
Status validate_inputs(const CubicSplinePath& path, const AxisLimits& limits, const ToppraOptions& options,
                       const Trajectory* out) {
  if (out == nullptr) return Status::Error(Status::Code::kInvalidInput, "plan_time_optimal: null output");
  if (path.empty()) return Status::Error(Status::Code::kInvalidInput, "plan_time_optimal: empty path");
  Status st = validate_limits(limits);
  if (!st.ok()) return st;
  if (options.grid_intervals < 2 || options.grid_intervals > 10'000'000) {
    return Status::Error(Status::Code::kInvalidInput, "plan_time_optimal: grid_intervals must be in [2, 1e7], got " +
                                                          std::to_string(options.grid_intervals));
  }
  if (!std::isfinite(options.start_path_speed_mps) || options.start_path_speed_mps < 0.0) {
    return Status::Error(Status::Code::kInvalidInput, "plan_time_optimal: start_path_speed_mps must be finite and >= 0, got " +
                                                          std::to_string(options.start_path_speed_mps));
  }
  return Status::Ok();
}

// Velocity bound on x = sd^2 where the path tangent is d1: min_j (v_j / |q'_j|)^2 [m^2/s^2].
double velocity_bound(const Vec3& d1, const AxisLimits& limits) {
  double x = kHuge;
  for (int j = 0; j < 3; ++j) {
    const double d = std::abs(d1[j]);
    const double v = limits.v_max_mps[j];
    if (d * kHuge > v) x = std::min(x, (v / d) * (v / d));
  }
  return x;
}

// The uniform grid with the path data at its points and the extra points
// strictly inside its intervals: extra[extra_begin[i] .. extra_begin[i + 1])
// belong to interval i.
struct Grid {
  double ds = 0.0;                // interval length [m]
  std::vector<double> s;          // arc length of grid point i [m]
  std::vector<Vec3> dq, ddq;      // q'(s_i) [-], q''(s_i) [1/m]
  std::vector<double> xv;         // velocity bound on x at s_i [m^2/s^2]
  std::vector<ExtraPoint> extra;
  std::vector<int> extra_begin;
};

// Grid points s_i = i ds (the last one exactly L), their path derivatives and velocity bounds.
void sample_grid(const CubicSplinePath& path, const AxisLimits& limits, double L, int N, Grid* g) {
  const size_t n1 = static_cast<size_t>(N) + 1;
  g->ds = L / N;
  g->s.resize(n1);
  g->dq.resize(n1);
  g->ddq.resize(n1);
  g->xv.resize(n1);
  for (size_t i = 0; i < n1; ++i) {
    g->s[i] = (i + 1 == n1) ? L : static_cast<double>(i) * g->ds;
    path.eval(g->s[i], nullptr, &g->dq[i], &g->ddq[i]);
    g->xv[i] = velocity_bound(g->dq[i], limits);
  }
}

// Interior spline knots and 7 evenly spaced points of every segment shorter than 8 ds [m], sorted.
std::vector<double> special_points(const CubicSplinePath& path, double ds) {
  std::vector<double> special;
  const std::vector<double>& kn = path.knots_m();
  for (size_t k = 0; k + 1 < kn.size(); ++k) {
    if (k > 0) special.push_back(kn[k]);
    const double h = kn[k + 1] - kn[k];
    if (h < 8.0 * ds) {
      for (int m = 1; m < 8; ++m) special.push_back(kn[k] + h * m / 8.0);
    }
  }
  return special;
}

// Appends the extra point at arc length sp [m] inside interval i.
void add_extra(const CubicSplinePath& path, const AxisLimits& limits, size_t i, double sp, bool accel, Grid* g) {
  ExtraPoint e;
  e.accel = accel;
  e.delta = sp - g->s[i];
  path.eval(sp, nullptr, &e.dq, &e.ddq);
  e.xv = velocity_bound(e.dq, limits);
  g->extra.push_back(e);
}

// Extra constraint points strictly inside the intervals (see toppra.hpp):
// the midpoint of every interval (velocity and acceleration), its quarter
// points (velocity only), every interior spline knot, and 7 evenly spaced
// points in every spline segment shorter than 8 ds.
void add_extra_points(const CubicSplinePath& path, const AxisLimits& limits, const ToppraOptions& options,
                      Grid* g) {
  const std::vector<double>& s = g->s;
  const size_t n1 = s.size();
  const double ds = g->ds;
  std::vector<double> special = special_points(path, ds);
  g->extra.reserve(3 * n1 + special.size());
  g->extra_begin.assign(n1, 0);
  if (!options.interior_points) special.clear();
  size_t next_special = 0;
  for (size_t i = 0; i + 1 < n1; ++i) {
    g->extra_begin[i] = static_cast<int>(g->extra.size());
    if (!options.interior_points) continue;
    add_extra(path, limits, i, 0.5 * (s[i] + s[i + 1]), true, g);
    add_extra(path, limits, i, 0.75 * s[i] + 0.25 * s[i + 1], false, g);
    add_extra(path, limits, i, 0.25 * s[i] + 0.75 * s[i + 1], false, g);
    while (next_special < special.size() && special[next_special] < s[i + 1]) {
      const double sp = special[next_special++];
      if (sp > s[i] && std::abs(sp - 0.5 * (s[i] + s[i + 1])) > 1e-12 * ds) add_extra(path, limits, i, sp, true, g);
    }
  }
  g->extra_begin[n1 - 1] = static_cast<int>(g->extra.size());
}

// The static half-planes of stage i (all but the reach constraint) into *stage.
void build_stage(const Grid& g, const AxisLimits& limits, size_t i, Stage* stage) {
  stage->begin(g.xv[i]);
  add_accel_point(g.dq[i], g.ddq[i], 0.0, limits.a_max_mps2, stage);             // at s_i
  add_accel_point(g.dq[i + 1], g.ddq[i + 1], g.ds, limits.a_max_mps2, stage);  // at s_{i+1}
  for (int k = g.extra_begin[i]; k < g.extra_begin[i + 1]; ++k) {
    const ExtraPoint& e = g.extra[static_cast<size_t>(k)];
    if (e.accel) add_accel_point(e.dq, e.ddq, e.delta, limits.a_max_mps2, stage);
    stage->add_upper(2.0 * e.delta, e.xv);  // x(s) = x + 2 delta u <= xv(s)
  }
}

// Backward pass: controllable sets K_i = [0, xmax_i] [m^2/s^2], K_N = {0}.
Status backward_pass(const Grid& g, const AxisLimits& limits, Stage* stage, std::vector<double>* xmax_out) {
  const size_t n1 = g.s.size();
  std::vector<double>& xmax = *xmax_out;
  xmax.resize(n1);
  xmax[n1 - 1] = 0.0;
  for (size_t i = n1 - 1; i-- > 0;) {
    build_stage(g, limits, i, stage);
    xmax[i] = controllable_xmax(view(*stage, g.ds, xmax[i + 1]));
    if (!std::isfinite(xmax[i])) {
      return Status::Error(Status::Code::kNonFinite,
                           "plan_time_optimal: non-finite controllable set at grid point " + std::to_string(i));
    }
  }
  return Status::Ok();
}

// Forward greedy pass: x_0 = min(x0, xmax_0), the largest u keeping x_{i+1} in K_{i+1}; x = sd^2 [m^2/s^2].
Status forward_pass(const Grid& g, const AxisLimits& limits, const std::vector<double>& xmax, double x0,
                    Stage* stage, std::vector<double>* x_out) {
  const size_t n1 = g.s.size();
  const double ds = g.ds;
  std::vector<double>& x = *x_out;
  x.resize(n1);
  x[0] = std::min(x0, xmax[0]);
  for (size_t i = 0; i + 1 < n1; ++i) {
    build_stage(g, limits, i, stage);
    StageView::Line active{};
    const double u = view(*stage, ds, xmax[i + 1]).upper_at(x[i], &active);
    const double xn = std::clamp(x[i] + 2.0 * ds * u, 0.0, xmax[i + 1]);
    if (!std::isfinite(xn)) {
      return Status::Error(Status::Code::kNonFinite,
                           "plan_time_optimal: non-finite path speed at grid point " + std::to_string(i + 1));
    }
    x[i + 1] = xn;
  }
  x[n1 - 1] = 0.0;
  return Status::Ok();
}

// Path speed sd [m/s], time stamps t [s]; u [m/s^2] recomputed from the final x so that s(t) hits the grid.
Status time_stamps(const std::vector<double>& s, const std::vector<double>& x, std::vector<double>* sd_out,
                   std::vector<double>* u_out, std::vector<double>* t_out) {
  const size_t n1 = s.size();
  std::vector<double>& sd = *sd_out;
  std::vector<double>& u = *u_out;
  std::vector<double>& t = *t_out;
  sd.resize(n1);
  u.resize(n1 - 1);
  t.resize(n1);
  for (size_t i = 0; i < n1; ++i) sd[i] = std::sqrt(x[i]);
  t[0] = 0.0;
  for (size_t i = 0; i + 1 < n1; ++i) {
    const double sum = sd[i] + sd[i + 1];
    if (!(sum > 0.0)) {
      return Status::Error(Status::Code::kInfeasible,
                           "plan_time_optimal: path speed is zero on interval " + std::to_string(i) +
                               " (the limits admit no motion there)");
    }
    const double h = s[i + 1] - s[i];
    t[i + 1] = t[i] + 2.0 * h / sum;
    u[i] = (x[i + 1] - x[i]) / (2.0 * h);
  }
  return Status::Ok();
}

}  // namespace

Status plan_time_optimal(const CubicSplinePath& path, const AxisLimits& limits, const ToppraOptions& options,
                         Trajectory* out) {
  Status st = validate_inputs(path, limits, options, out);
  if (!st.ok()) return st;

  const double L = path.length_m();
  if (path.num_segments() == 0 || !(L > 0.0)) {
    *out = Trajectory::from_grid(path, {0.0}, {0.0}, {}, {0.0});
    return Status::Ok();
  }

  Grid grid;
  sample_grid(path, limits, L, options.grid_intervals, &grid);
  add_extra_points(path, limits, options, &grid);

  Stage stage;  // one buffer for every stage of both passes
  stage.reserve(64);
  std::vector<double> xmax, x;
  st = backward_pass(grid, limits, &stage, &xmax);
  if (!st.ok()) return st;
  const double sd0 = options.start_path_speed_mps;
  st = forward_pass(grid, limits, xmax, sd0 * sd0, &stage, &x);
  if (!st.ok()) return st;

  std::vector<double> sd, u, t;
  st = time_stamps(grid.s, x, &sd, &u, &t);
  if (!st.ok()) return st;
  *out = Trajectory::from_grid(path, std::move(grid.s), std::move(sd), std::move(u), std::move(t));
  return Status::Ok();
}

Status plan_time_optimal(const std::vector<Vec3>& points_W_m, const AxisLimits& limits,
                         const ToppraOptions& options, Trajectory* out) {
  if (out == nullptr) return Status::Error(Status::Code::kInvalidInput, "plan_time_optimal: null output");
  CubicSplinePath path;
  Status st = CubicSplinePath::fit(points_W_m, &path);
  if (!st.ok()) return st;
  return plan_time_optimal(path, limits, options, out);
}

}  // namespace apfsim::planning
