#include "control/mpc/mpc_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::control {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool positive_finite(const Vec3& v) { return v.allFinite() && (v.array() > 0.0).all(); }
bool nonnegative_finite(const Vec3& v) { return v.allFinite() && (v.array() >= 0.0).all(); }
}  // namespace

Eigen::Matrix4d MpcTracker::transition(double h) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Identity();
  A(0, 1) = h;
  A(0, 2) = h * h / 2.0;
  A(0, 3) = h * h * h / 6.0;
  A(1, 2) = h;
  A(1, 3) = h * h / 2.0;
  A(2, 3) = h;
  return A;
}

Eigen::Vector4d MpcTracker::input_vector(double h) {
  return Eigen::Vector4d(h * h * h * h / 24.0, h * h * h / 6.0, h * h / 2.0, h);
}

Status MpcTracker::configure(const MpcConfig& c) {
  configured_ = false;
  if (c.horizon < 2 || c.horizon > 200) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: horizon must be in [2, 200]");
  }
  if (!(c.dt_first_s > 0.0) || !(c.dt_rest_s > 0.0) || !std::isfinite(c.dt_first_s) ||
      !std::isfinite(c.dt_rest_s)) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: step lengths must be positive");
  }
  if (!positive_finite(c.q_position) || !nonnegative_finite(c.q_velocity) ||
      !nonnegative_finite(c.q_acceleration) || !nonnegative_finite(c.q_jerk) ||
      !positive_finite(c.p_snap)) {
    return Status::Error(Status::Code::kInvalidInput,
                         "mpc: weights must be finite, q_position and p_snap > 0");
  }
  if (!positive_finite(c.v_max_mps) || !positive_finite(c.a_max_mps2) ||
      !positive_finite(c.j_max_mps3) || !positive_finite(c.s_max_mps4)) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: limits must be positive and finite");
  }
  if (c.max_qp_iterations < 1 || !(c.qp_primal_tolerance > 0.0) ||
      !(c.soft_penalty_near > 0.0) || !(c.soft_penalty_far > 0.0) ||
      !std::isfinite(c.soft_penalty_near) || !std::isfinite(c.soft_penalty_far) ||
      !(c.soft_near_until_s >= 0.0)) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: invalid solver/soft settings");
  }
  config_ = c;
  N_ = c.horizon;
  dt_.assign(N_, c.dt_rest_s);
  dt_[0] = c.dt_first_s;
  sigma_.resize(N_);
  for (int k = 0; k < N_; ++k) {
    const double w = c.scale_input_weight_by_dt ? dt_[k] / c.dt_rest_s : 1.0;
    sigma_[k] = 1.0 / std::sqrt(w);
  }
  t_ref_.resize(N_);
  double acc = 0.0;
  for (int k = 0; k < N_; ++k) {
    acc += dt_[k];
    t_ref_[k] = acc;
  }
  A0_ = transition(dt_[0]);
  B0_ = input_vector(dt_[0]);
  for (int ax = 0; ax < 3; ++ax) {
    Status s = build_axis(ax);
    if (!s.ok()) return s;
  }
  hold_ref_.assign(N_, Vec3::Zero());
  configured_ = true;
  reset(state_);
  return Status::Ok();
}

Status MpcTracker::build_axis(int ax) {
  const MpcConfig& c = config_;
  const int N = N_;
  Axis& a = axes_[ax];
  a.Phi.setZero(4 * N, 4);
  a.Gamma.setZero(4 * N, N);
  Eigen::Matrix4d Phi = Eigen::Matrix4d::Identity();
  Eigen::MatrixXd Gam = Eigen::MatrixXd::Zero(4, N);
  for (int i = 1; i <= N; ++i) {
    const double h = dt_[i - 1];
    const Eigen::Matrix4d Ak = transition(h);
    Phi = (Ak * Phi).eval();
    Gam = (Ak * Gam).eval();
    Gam.col(i - 1) += input_vector(h) * sigma_[i - 1];
    a.Phi.block<4, 4>(4 * (i - 1), 0) = Phi;
    a.Gamma.block(4 * (i - 1), 0, 4, N) = Gam;
  }
  Eigen::VectorXd qdiag(4 * N);
  for (int i = 0; i < N; ++i) {
    qdiag(4 * i + 0) = c.q_position(ax);
    qdiag(4 * i + 1) = c.q_velocity(ax);
    qdiag(4 * i + 2) = c.q_acceleration(ax);
    qdiag(4 * i + 3) = c.q_jerk(ax);
  }
  const Eigen::MatrixXd QG = qdiag.asDiagonal() * a.Gamma;
  Eigen::MatrixXd H = a.Gamma.transpose() * QG;
  H.diagonal().array() += c.p_snap(ax);
  H = (0.5 * (H + H.transpose())).eval();
  a.Gx = QG.transpose() * a.Phi;
  a.Fp.resize(N, N);
  a.Fv.resize(N, N);
  for (int i = 0; i < N; ++i) {
    a.Fp.col(i) = QG.row(4 * i + 0).transpose();
    a.Fv.col(i) = QG.row(4 * i + 1).transpose();
  }
  // Constraint points: every predicted state, plus intermediate points every
  // fine_spacing_s up to fine_until_s and every medium_spacing_s up to
  // medium_until_s (times from now), so that the part of the plan the next
  // ticks execute is checked on (close to) their own 10 ms grid.
  struct Point {
    double t;
    Eigen::Matrix4d phi;
    Eigen::MatrixXd gam;  // 4 x N
  };
  std::vector<Point> pts;
  std::vector<double> t_state(N + 1, 0.0);  // t_state[i]: time of predicted state i
  for (int i = 0; i < N; ++i) {
    t_state[i + 1] = t_state[i] + dt_[i];
    pts.push_back(Point{t_state[i + 1], a.Phi.block<4, 4>(4 * i, 0), a.Gamma.block(4 * i, 0, 4, N)});
  }
  auto add_points = [&](double spacing, double until) {
    if (!(spacing > 0.0)) return;
    for (int k = 1; k < N; ++k) {  // segment k: [t_state[k], t_state[k+1]]
      const double t0 = t_state[k];
      if (t0 >= until - 1e-9) break;
      const int sub = static_cast<int>(std::floor(dt_[k] / spacing + 1e-9));
      for (int m = 1; m < sub; ++m) {
        const double tau = m * spacing;
        if (t0 + tau > until + 1e-9 || tau > dt_[k] - 1e-9) break;
        const Eigen::Matrix4d At = transition(tau);
        Point q{t0 + tau, At * a.Phi.block<4, 4>(4 * (k - 1), 0),
                At * a.Gamma.block(4 * (k - 1), 0, 4, N)};
        q.gam.col(k) += input_vector(tau) * sigma_[k];
        pts.push_back(q);
      }
    }
  };
  add_points(c.fine_constraint_spacing_s, c.fine_constraint_until_s);
  // Medium points only where the fine ones do not reach.
  if (c.medium_constraint_spacing_s > 0.0) {
    const double fine_end = c.fine_constraint_spacing_s > 0.0 ? c.fine_constraint_until_s : 0.0;
    for (int k = 1; k < N; ++k) {
      const double t0 = t_state[k];
      if (t0 >= c.medium_constraint_until_s - 1e-9) break;
      if (t_state[k + 1] <= fine_end + 1e-9) continue;
      const int sub = static_cast<int>(std::floor(dt_[k] / c.medium_constraint_spacing_s + 1e-9));
      for (int m = 1; m < sub; ++m) {
        const double tau = m * c.medium_constraint_spacing_s;
        if (t0 + tau <= fine_end + 1e-9) continue;
        if (t0 + tau > c.medium_constraint_until_s + 1e-9) break;
        const Eigen::Matrix4d At = transition(tau);
        Point q{t0 + tau, At * a.Phi.block<4, 4>(4 * (k - 1), 0),
                At * a.Gamma.block(4 * (k - 1), 0, 4, N)};
        q.gam.col(k) += input_vector(tau) * sigma_[k];
        pts.push_back(q);
      }
    }
  }
  std::sort(pts.begin(), pts.end(), [](const Point& x, const Point& y) { return x.t < y.t; });
  const int np = static_cast<int>(pts.size());
  // Intersample rows for a: between two consecutive points (gap h, constant
  // snap) a(tau) peaks inside only if j and s have opposite signs, and the
  // peak is below a_i + j_i h/2; so |a_i + (h/2) j_i| <= a_max together with
  // |a_i|, |a_{i+1}| <= a_max bounds a in continuous time. Added where the
  // gap exceeds the fine spacing (the fine points are the executed ticks).
  std::vector<std::pair<int, double>> a_rows;  // (point, h/2)
  if (c.intersample_acceleration_rows) {
    const double fine = c.fine_constraint_spacing_s > 0.0 ? c.fine_constraint_spacing_s : 0.0;
    for (int i = 0; i + 1 < np; ++i) {
      const double h = pts[i + 1].t - pts[i].t;
      if (h > fine + 1e-9) a_rows.push_back({i, 0.5 * h});
    }
  }
  const int na = static_cast<int>(a_rows.size());
  const int mc = 3 * np + na;
  Eigen::MatrixXd C(mc, N);
  a.PhiC.resize(mc, 4);
  a.limit.resize(mc);
  std::vector<int> group(mc);  // slack index 0..5: type (v, a, j) + 3 * far
  const double lim[3] = {c.v_max_mps(ax), c.a_max_mps2(ax), c.j_max_mps3(ax)};
  auto far = [&](double t) { return t <= c.soft_near_until_s + 1e-9 ? 0 : 3; };
  for (int t = 0; t < 3; ++t) {
    for (int i = 0; i < np; ++i) {
      const int r = t * np + i;
      C.row(r) = pts[i].gam.row(1 + t);
      a.PhiC.row(r) = pts[i].phi.row(1 + t);
      a.limit(r) = lim[t];
      group[r] = t + far(pts[i].t);
    }
  }
  for (int q = 0; q < na; ++q) {
    const int i = a_rows[q].first;
    const double ch = a_rows[q].second;
    const int r = 3 * np + q;
    C.row(r) = pts[i].gam.row(2) + ch * pts[i].gam.row(3);
    a.PhiC.row(r) = pts[i].phi.row(2) + ch * pts[i].phi.row(3);
    a.limit(r) = lim[1];
    group[r] = 1 + far(pts[i].t);
  }
  a.zmax.resize(N);
  for (int k = 0; k < N; ++k) a.zmax(k) = c.s_max_mps4(ax) / sigma_[k];

  QpSettings qs;
  qs.max_iterations = c.max_qp_iterations;
  qs.primal_tolerance = c.qp_primal_tolerance;
  Status s = a.hard.setup(H, C, qs);
  if (!s.ok()) return Status::Error(s.code, "mpc: hard QP setup: " + s.message);

  // Softened problem: variables [z; e_near(v, a, j); e_far(v, a, j)].
  const int ns = N + 6;
  Eigen::VectorXd rho(6);
  rho << c.soft_penalty_near, c.soft_penalty_near, c.soft_penalty_near, c.soft_penalty_far,
      c.soft_penalty_far, c.soft_penalty_far;
  Eigen::MatrixXd Hs = Eigen::MatrixXd::Zero(ns, ns);
  Hs.topLeftCorner(N, N) = H;
  Hs.bottomRightCorner(6, 6).diagonal() = rho;
  Eigen::MatrixXd Cs = Eigen::MatrixXd::Zero(2 * mc, ns);
  for (int r = 0; r < mc; ++r) {
    Cs.row(r).head(N) = C.row(r);  // upper:  c z - e <= hi
    Cs(r, N + group[r]) = -1.0;
    Cs.row(mc + r).head(N) = C.row(r);  // lower:  c z + e >= lo
    Cs(mc + r, N + group[r]) = 1.0;
  }
  s = a.soft.setup(Hs, Cs, qs);
  if (!s.ok()) return Status::Error(s.code, "mpc: soft QP setup: " + s.message);

  a.g.setZero(N);
  a.lb = -a.zmax;
  a.ub = a.zmax;
  a.lo.setZero(mc);
  a.hi.setZero(mc);
  a.rp.setZero(N);
  a.rv.setZero(N);
  a.cx.setZero(mc);
  a.gs.setZero(ns);
  a.gs.tail(6) = rho;
  a.lbs.setZero(ns);
  a.ubs.setConstant(ns, kInf);
  a.lbs.head(N) = -a.zmax;
  a.ubs.head(N) = a.zmax;
  a.los.setConstant(2 * mc, -kInf);
  a.his.setConstant(2 * mc, kInf);
  a.plan_z.setZero(N);
  // Pre-size the results so that no tick allocates.
  a.res.x.setZero(N);
  a.res.y_box.setZero(N);
  a.res.y_A.setZero(mc);
  a.res_soft.x.setZero(ns);
  a.res_soft.y_box.setZero(ns);
  a.res_soft.y_A.setZero(2 * mc);
  return Status::Ok();
}

void MpcTracker::reset(const TrajectoryPoint& initial) {
  state_ = initial;
  for (Axis& a : axes_) {
    a.hard.clear_warm_start();
    a.soft.clear_warm_start();
    if (a.plan_z.size() > 0) a.plan_z.setZero();
    a.fallback_u = 0.0;
  }
  last_iterations_ = 0;
  last_softened_ = false;
}

std::vector<double> MpcTracker::reference_offsets_s() const {
  std::vector<double> t(N_);
  double acc = 0.0;
  for (int i = 0; i < N_; ++i) {
    acc += dt_[i];
    t[i] = acc;
  }
  return t;
}

void MpcTracker::predicted_positions(std::vector<Vec3>* out) const {
  out->assign(N_, Vec3::Zero());
  if (!configured_) return;
  for (int ax = 0; ax < 3; ++ax) {
    const Axis& a = axes_[ax];
    for (int i = 0; i < N_; ++i) {
      (*out)[i](ax) = a.Phi.row(4 * i).dot(a.x0) + a.Gamma.row(4 * i).dot(a.plan_z);
    }
  }
}

Status MpcTracker::solve_axis(int ax, bool with_velocity, double* u0, bool* softened,
                              int* iterations) {
  Axis& a = axes_[ax];
  *softened = false;
  a.g.noalias() = a.Gx * a.x0;
  a.g.noalias() -= a.Fp * a.rp;
  if (with_velocity) a.g.noalias() -= a.Fv * a.rv;
  a.cx.noalias() = a.PhiC * a.x0;
  a.lo = -a.limit - a.cx;
  a.hi = a.limit - a.cx;

  Status s = a.hard.solve(a.g, a.lb, a.ub, a.lo, a.hi, &a.res, true);
  *iterations = a.res.iterations;
  const Eigen::VectorXd* z = &a.res.x;
  if (s.code == Status::Code::kInfeasible) {
    const int N = N_;
    const int mc = static_cast<int>(a.limit.size());
    a.gs.head(N) = a.g;
    a.his.head(mc) = a.hi;
    a.los.tail(mc) = a.lo;
    s = a.soft.solve(a.gs, a.lbs, a.ubs, a.los, a.his, &a.res_soft, true);
    *iterations += a.res_soft.iterations;
    z = &a.res_soft.x;
    *softened = true;
  }
  const double smax = config_.s_max_mps4(ax);
  if (s.ok() && z->size() >= N_ && z->head(N_).allFinite()) {
    a.plan_z = z->head(N_);
    *u0 = std::clamp(sigma_[0] * a.plan_z(0), -smax, smax);
    a.fallback_u = std::clamp(sigma_[1] * a.plan_z(1), -smax, smax);
    return s;
  }
  if (s.ok()) s = Status::Error(Status::Code::kNonFinite, "mpc: QP solution not finite");
  // Fallback: continue the last successful plan.
  *u0 = a.fallback_u;
  a.plan_z.setZero();
  a.plan_z(0) = a.fallback_u / sigma_[0];
  return s;
}

Status MpcTracker::step(const std::vector<Vec3>& ref_p_W_m, TrajectoryPoint* setpoint) {
  static const std::vector<Vec3> kNoVelocity;
  return step(ref_p_W_m, kNoVelocity, setpoint);
}

Status MpcTracker::step(const std::vector<Vec3>& ref_p_W_m, const std::vector<Vec3>& ref_v_W_mps,
                        TrajectoryPoint* setpoint) {
  if (!configured_) {
    if (setpoint != nullptr) *setpoint = state_;
    return Status::Error(Status::Code::kInvalidInput, "mpc: step() before configure()");
  }
  Status input_status = Status::Ok();
  const std::vector<Vec3>* ref = &ref_p_W_m;
  bool with_velocity = !ref_v_W_mps.empty();
  const bool sized = static_cast<int>(ref_p_W_m.size()) == N_ &&
                    (!with_velocity || static_cast<int>(ref_v_W_mps.size()) == N_);
  bool finite = true;
  if (sized) {
    for (int i = 0; i < N_ && finite; ++i) {
      finite = ref_p_W_m[i].allFinite() && (!with_velocity || ref_v_W_mps[i].allFinite());
    }
  }
  if (!sized || !finite) {
    // Stop around the current position.
    std::fill(hold_ref_.begin(), hold_ref_.end(), state_.p_W_m);
    ref = &hold_ref_;
    with_velocity = false;
    input_status = sized ? Status::Error(Status::Code::kNonFinite, "mpc: non-finite reference sample")
                         : Status::Error(Status::Code::kInvalidInput,
                                         "mpc: reference must have `horizon` samples");
  }

  Status status = Status::Ok();
  last_iterations_ = 0;
  last_softened_ = false;
  TrajectoryPoint next = state_;
  for (int ax = 0; ax < 3; ++ax) {
    Axis& a = axes_[ax];
    a.x0 << state_.p_W_m(ax), state_.v_W_mps(ax), state_.a_W_mps2(ax), state_.j_W_mps3(ax);
    for (int i = 0; i < N_; ++i) a.rp(i) = (*ref)[i](ax);
    if (config_.reference_clip_margin_s > 0.0) {
      // Reference governor: samples farther than the vehicle could get at
      // v_max are pulled in to that distance (+ margin). The plan is the same
      // full-speed motion, the QP stays well scaled and needs far fewer
      // active-set changes after far-away jumps.
      const double vmax = config_.v_max_mps(ax);
      for (int i = 0; i < N_; ++i) {
        const double reach = vmax * (t_ref_[i] + config_.reference_clip_margin_s);
        a.rp(i) = std::clamp(a.rp(i), a.x0(0) - reach, a.x0(0) + reach);
      }
    }
    if (with_velocity) {
      for (int i = 0; i < N_; ++i) a.rv(i) = ref_v_W_mps[i](ax);
    }
    double u0 = 0.0;
    bool softened = false;
    int it = 0;
    Status s = solve_axis(ax, with_velocity, &u0, &softened, &it);
    last_iterations_ += it;
    axis_iterations_[ax] = it;
    last_softened_ = last_softened_ || softened;
    Eigen::Vector4d x1 = A0_ * a.x0 + B0_ * u0;
    if (!s.ok()) {
      // Safe fallback: never push v, a, j further out than limit or previous value.
      const double lim[3] = {config_.v_max_mps(ax), config_.a_max_mps2(ax), config_.j_max_mps3(ax)};
      for (int t = 0; t < 3; ++t) {
        const double bound = std::max(lim[t], std::abs(a.x0(1 + t)));
        x1(1 + t) = std::clamp(x1(1 + t), -bound, bound);
      }
      if (status.ok()) status = s;
    }
    if (!x1.allFinite()) {
      x1 = a.x0;
      x1(3) = 0.0;
      if (status.ok() || status.code != Status::Code::kNonFinite) {
        status = Status::Error(Status::Code::kNonFinite, "mpc: virtual state not finite");
      }
    }
    next.p_W_m(ax) = x1(0);
    next.v_W_mps(ax) = x1(1);
    next.a_W_mps2(ax) = x1(2);
    next.j_W_mps3(ax) = x1(3);
  }
  next.t_s = state_.t_s + config_.dt_first_s;
  state_ = next;
  if (setpoint != nullptr) *setpoint = state_;
  if (!input_status.ok()) return input_status;
  return status;
}

}  // namespace apfsim::control
