#include "control/mpc/chain_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace apfsim::control {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }
bool nonnegative_finite(double v) { return std::isfinite(v) && v >= 0.0; }
}  // namespace

Eigen::Matrix4d ChainMpc::transition(double h) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Identity();
  A(0, 1) = h;
  A(0, 2) = h * h / 2.0;
  A(0, 3) = h * h * h / 6.0;
  A(1, 2) = h;
  A(1, 3) = h * h / 2.0;
  A(2, 3) = h;
  return A;
}

Eigen::Vector4d ChainMpc::input_vector(double h) {
  return Eigen::Vector4d(h * h * h * h / 24.0, h * h * h / 6.0, h * h / 2.0, h);
}

Status ChainMpc::configure(const ChainMpcConfig& c) {
  configured_ = false;
  if (c.horizon < 2 || c.horizon > 200) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: horizon must be in [2, 200]");
  }
  if (!positive_finite(c.dt_first_s) || !positive_finite(c.dt_rest_s)) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: step lengths must be positive");
  }
  if (!positive_finite(c.q_p) || !nonnegative_finite(c.q_v) || !nonnegative_finite(c.q_a) ||
      !nonnegative_finite(c.q_j) || !positive_finite(c.p_snap)) {
    return Status::Error(Status::Code::kInvalidInput,
                         "mpc: weights must be finite, q_position and p_snap > 0");
  }
  if (!positive_finite(c.v_max) || !positive_finite(c.a_max) || !positive_finite(c.j_max) ||
      !positive_finite(c.s_max)) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: limits must be positive and finite");
  }
  if (c.max_qp_iterations < 1 || !(c.qp_primal_tolerance > 0.0) ||
      !positive_finite(c.soft_penalty_near) || !positive_finite(c.soft_penalty_far) ||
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
  Status s = build();
  if (!s.ok()) return s;
  configured_ = true;
  reset(x_);
  return Status::Ok();
}

void ChainMpc::build_prediction() {
  const int N = N_;
  Phi_.setZero(4 * N, 4);
  Gamma_.setZero(4 * N, N);
  Eigen::Matrix4d Phi = Eigen::Matrix4d::Identity();
  Eigen::MatrixXd Gam = Eigen::MatrixXd::Zero(4, N);
  for (int i = 1; i <= N; ++i) {
    const double h = dt_[i - 1];
    const Eigen::Matrix4d Ak = transition(h);
    Phi = (Ak * Phi).eval();
    Gam = (Ak * Gam).eval();
    Gam.col(i - 1) += input_vector(h) * sigma_[i - 1];
    Phi_.block<4, 4>(4 * (i - 1), 0) = Phi;
    Gamma_.block(4 * (i - 1), 0, 4, N) = Gam;
  }
}

Eigen::MatrixXd ChainMpc::build_cost() {
  const ChainMpcConfig& c = config_;
  const int N = N_;
  Eigen::VectorXd qdiag(4 * N);
  for (int i = 0; i < N; ++i) {
    qdiag(4 * i + 0) = c.q_p;
    qdiag(4 * i + 1) = c.q_v;
    qdiag(4 * i + 2) = c.q_a;
    qdiag(4 * i + 3) = c.q_j;
  }
  // Cost 1/2 z'Hz + g'z with H = Gamma' Q Gamma + P I (scaled inputs: the
  // weight w_k is folded into sigma_k) and g = Gamma' Q (Phi x0 - r).
  const Eigen::MatrixXd QG = qdiag.asDiagonal() * Gamma_;
  Eigen::MatrixXd H = Gamma_.transpose() * QG;
  H.diagonal().array() += c.p_snap;
  H = (0.5 * (H + H.transpose())).eval();
  Gx_ = QG.transpose() * Phi_;
  Fp_.resize(N, N);
  Fv_.resize(N, N);
  for (int i = 0; i < N; ++i) {
    Fp_.col(i) = QG.row(4 * i + 0).transpose();
    Fv_.col(i) = QG.row(4 * i + 1).transpose();
  }
  return H;
}

std::vector<double> ChainMpc::state_times() const {
  std::vector<double> t_state(N_ + 1, 0.0);
  for (int i = 0; i < N_; ++i) t_state[i + 1] = t_state[i] + dt_[i];
  return t_state;
}

ChainMpc::ConstraintPoint ChainMpc::point_in_step(int k, double t0, double tau) {
  const int N = N_;
  const Eigen::Matrix4d At = transition(tau);
  ConstraintPoint q{t0 + tau, At * Phi_.block<4, 4>(4 * (k - 1), 0),
                    At * Gamma_.block(4 * (k - 1), 0, 4, N)};
  q.gam.col(k) += input_vector(tau) * sigma_[k];
  return q;
}

void ChainMpc::add_fine_points(const std::vector<double>& t_state, double spacing, double until,
                               std::vector<ConstraintPoint>* pts) {
  if (!(spacing > 0.0)) return;
  for (int k = 1; k < N_; ++k) {  // segment k: [t_state[k], t_state[k+1]]
    const double t0 = t_state[k];
    if (t0 >= until - 1e-9) break;
    const int sub = static_cast<int>(std::floor(dt_[k] / spacing + 1e-9));
    for (int m = 1; m < sub; ++m) {
      const double tau = m * spacing;
      if (t0 + tau > until + 1e-9 || tau > dt_[k] - 1e-9) break;
      pts->push_back(point_in_step(k, t0, tau));
    }
  }
}

void ChainMpc::add_medium_points(const std::vector<double>& t_state,
                                 std::vector<ConstraintPoint>* pts) {
  const ChainMpcConfig& c = config_;
  if (!(c.medium_constraint_spacing_s > 0.0)) return;
  const double fine_end = c.fine_constraint_spacing_s > 0.0 ? c.fine_constraint_until_s : 0.0;
  for (int k = 1; k < N_; ++k) {
    const double t0 = t_state[k];
    if (t0 >= c.medium_constraint_until_s - 1e-9) break;
    if (t_state[k + 1] <= fine_end + 1e-9) continue;
    const int sub = static_cast<int>(std::floor(dt_[k] / c.medium_constraint_spacing_s + 1e-9));
    for (int m = 1; m < sub; ++m) {
      const double tau = m * c.medium_constraint_spacing_s;
      if (t0 + tau <= fine_end + 1e-9) continue;
      if (t0 + tau > c.medium_constraint_until_s + 1e-9) break;
      pts->push_back(point_in_step(k, t0, tau));
    }
  }
}

std::vector<ChainMpc::ConstraintPoint> ChainMpc::constraint_points() {
  const ChainMpcConfig& c = config_;
  const int N = N_;
  const std::vector<double> t_state = state_times();  // t_state[i]: time of predicted state i
  std::vector<ConstraintPoint> pts;
  for (int i = 0; i < N; ++i) {
    pts.push_back(ConstraintPoint{t_state[i + 1], Phi_.block<4, 4>(4 * i, 0),
                                  Gamma_.block(4 * i, 0, 4, N)});
  }
  add_fine_points(t_state, c.fine_constraint_spacing_s, c.fine_constraint_until_s, &pts);
  add_medium_points(t_state, &pts);  // only where the fine ones do not reach
  std::sort(pts.begin(), pts.end(),
            [](const ConstraintPoint& x, const ConstraintPoint& y) { return x.t < y.t; });
  return pts;
}

std::vector<std::pair<int, double>> ChainMpc::intersample_rows(
    const std::vector<ConstraintPoint>& pts) const {
  const ChainMpcConfig& c = config_;
  const int np = static_cast<int>(pts.size());
  std::vector<std::pair<int, double>> a_rows;  // (point, h/2)
  if (c.intersample_acceleration_rows) {
    const double fine = c.fine_constraint_spacing_s > 0.0 ? c.fine_constraint_spacing_s : 0.0;
    for (int i = 0; i + 1 < np; ++i) {
      const double h = pts[i + 1].t - pts[i].t;
      if (h > fine + 1e-9) a_rows.push_back({i, 0.5 * h});
    }
  }
  return a_rows;
}

Eigen::MatrixXd ChainMpc::build_constraints(const std::vector<ConstraintPoint>& pts,
                                            const std::vector<std::pair<int, double>>& a_rows,
                                            std::vector<int>* group) {
  const ChainMpcConfig& c = config_;
  const int np = static_cast<int>(pts.size());
  const int na = static_cast<int>(a_rows.size());
  const int mc = 3 * np + na;
  Eigen::MatrixXd C(mc, N_);
  PhiC_.resize(mc, 4);
  limit_.resize(mc);
  group->assign(mc, 0);
  const double lim[3] = {c.v_max, c.a_max, c.j_max};
  auto far = [&](double t) { return t <= c.soft_near_until_s + 1e-9 ? 0 : 3; };
  for (int t = 0; t < 3; ++t) {
    for (int i = 0; i < np; ++i) {
      const int r = t * np + i;
      C.row(r) = pts[i].gam.row(1 + t);
      PhiC_.row(r) = pts[i].phi.row(1 + t);
      limit_(r) = lim[t];
      (*group)[r] = t + far(pts[i].t);
    }
  }
  for (int q = 0; q < na; ++q) {
    const int i = a_rows[q].first;
    const double ch = a_rows[q].second;
    const int r = 3 * np + q;
    C.row(r) = pts[i].gam.row(2) + ch * pts[i].gam.row(3);
    PhiC_.row(r) = pts[i].phi.row(2) + ch * pts[i].phi.row(3);
    limit_(r) = lim[1];
    (*group)[r] = 1 + far(pts[i].t);
  }
  return C;
}

Status ChainMpc::setup_soft(const Eigen::MatrixXd& H, const Eigen::MatrixXd& C,
                            const std::vector<int>& group, const Eigen::VectorXd& rho,
                            const QpSettings& qs) {
  const int N = N_;
  const int mc = static_cast<int>(C.rows());
  const int ns = N + 6;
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
  return soft_.setup(Hs, Cs, qs);
}

void ChainMpc::size_work_vectors(int mc, const Eigen::VectorXd& rho) {
  const int N = N_;
  const int ns = N + 6;
  g_.setZero(N);
  lb_ = -zmax_;
  ub_ = zmax_;
  lo_.setZero(mc);
  hi_.setZero(mc);
  rp_.setZero(N);
  rv_.setZero(N);
  cx_.setZero(mc);
  gs_.setZero(ns);
  gs_.tail(6) = rho;
  lbs_.setZero(ns);
  ubs_.setConstant(ns, kInf);
  lbs_.head(N) = -zmax_;
  ubs_.head(N) = zmax_;
  los_.setConstant(2 * mc, -kInf);
  his_.setConstant(2 * mc, kInf);
  plan_z_.setZero(N);
  // Pre-size the results so that no tick allocates.
  res_.x.setZero(N);
  res_soft_.x.setZero(ns);
}

Status ChainMpc::build() {
  const ChainMpcConfig& c = config_;
  const int N = N_;
  build_prediction();
  const Eigen::MatrixXd H = build_cost();
  // Constraint points: every predicted state, plus intermediate points every
  // fine_spacing_s up to fine_until_s and every medium_spacing_s up to
  // medium_until_s (times from now), so that the part of the plan the next
  // ticks execute is checked on (close to) their own 10 ms grid.
  const std::vector<ConstraintPoint> pts = constraint_points();
  // Intersample rows for a: between two consecutive points (gap h, constant
  // snap) a(tau) peaks inside only if j and s have opposite signs, and the
  // peak is below a_i + j_i h/2; so |a_i + (h/2) j_i| <= a_max together with
  // |a_i|, |a_{i+1}| <= a_max bounds a in continuous time. Added where the
  // gap exceeds the fine spacing (the fine points are the executed ticks).
  const std::vector<std::pair<int, double>> a_rows = intersample_rows(pts);
  std::vector<int> group;  // slack index 0..5: type (v, a, j) + 3 * far
  const Eigen::MatrixXd C = build_constraints(pts, a_rows, &group);
  const int mc = static_cast<int>(C.rows());
  zmax_.resize(N);
  for (int k = 0; k < N; ++k) zmax_(k) = c.s_max / sigma_[k];

  QpSettings qs;
  qs.max_iterations = c.max_qp_iterations;
  qs.primal_tolerance = c.qp_primal_tolerance;
  qs.report_dual_and_objective = false;  // only the plan is used
  Status s = hard_.setup(H, C, qs);
  if (!s.ok()) return Status::Error(s.code, "mpc: hard QP setup: " + s.message);

  // Softened problem: variables [z; e_near(v, a, j); e_far(v, a, j)].
  Eigen::VectorXd rho(6);
  rho << c.soft_penalty_near, c.soft_penalty_near, c.soft_penalty_near, c.soft_penalty_far,
      c.soft_penalty_far, c.soft_penalty_far;
  s = setup_soft(H, C, group, rho, qs);
  if (!s.ok()) return Status::Error(s.code, "mpc: soft QP setup: " + s.message);
  size_work_vectors(mc, rho);
  return Status::Ok();
}

void ChainMpc::reset(const Eigen::Vector4d& x) {
  x_ = x;
  hard_.clear_warm_start();
  soft_.clear_warm_start();
  if (plan_z_.size() > 0) plan_z_.setZero();
  fallback_u_ = 0.0;
  last_iterations_ = 0;
  last_softened_ = false;
  last_state_held_ = false;
}

std::vector<double> ChainMpc::reference_offsets_s() const {
  std::vector<double> t(N_);
  double acc = 0.0;
  for (int i = 0; i < N_; ++i) {
    acc += dt_[i];
    t[i] = acc;
  }
  return t;
}

double ChainMpc::predicted_position(int i) const {
  return Phi_.row(4 * i).dot(x0_) + Gamma_.row(4 * i).dot(plan_z_);
}

Status ChainMpc::solve(bool with_velocity, double* u0) {
  last_softened_ = false;
  g_.noalias() = Gx_ * x0_;
  g_.noalias() -= Fp_ * rp_;
  if (with_velocity) g_.noalias() -= Fv_ * rv_;
  cx_.noalias() = PhiC_ * x0_;
  lo_ = -limit_ - cx_;
  hi_ = limit_ - cx_;

  Status s = hard_.solve(g_, lb_, ub_, lo_, hi_, &res_, true);
  last_iterations_ = res_.iterations;
  const Eigen::VectorXd* z = &res_.x;
  if (s.code == Status::Code::kInfeasible) {
    const int N = N_;
    const int mc = static_cast<int>(limit_.size());
    gs_.head(N) = g_;
    his_.head(mc) = hi_;
    los_.tail(mc) = lo_;
    s = soft_.solve(gs_, lbs_, ubs_, los_, his_, &res_soft_, true);
    last_iterations_ += res_soft_.iterations;
    z = &res_soft_.x;
    last_softened_ = true;
  }
  const double smax = config_.s_max;
  if (s.ok() && z->size() >= N_ && z->head(N_).allFinite()) {
    plan_z_ = z->head(N_);
    *u0 = std::clamp(sigma_[0] * plan_z_(0), -smax, smax);
    fallback_u_ = std::clamp(sigma_[1] * plan_z_(1), -smax, smax);
    return s;
  }
  if (s.ok()) s = Status::Error(Status::Code::kNonFinite, "mpc: QP solution not finite");
  // Fallback: continue the last successful plan.
  *u0 = fallback_u_;
  plan_z_.setZero();
  plan_z_(0) = fallback_u_ / sigma_[0];
  return s;
}

Status ChainMpc::advance(bool with_velocity) {
  if (config_.reference_clip_margin_s > 0.0) {
    // Reference governor: samples farther than the chain could get at v_max
    // are pulled in to that distance (+ margin). The plan is the same
    // full-speed motion, the QP stays well scaled and needs far fewer
    // active-set changes after far-away jumps.
    const double vmax = config_.v_max;
    for (int i = 0; i < N_; ++i) {
      const double reach = vmax * (t_ref_[i] + config_.reference_clip_margin_s);
      rp_(i) = std::clamp(rp_(i), x0_(0) - reach, x0_(0) + reach);
    }
  }
  double u0 = 0.0;
  Status s = solve(with_velocity, &u0);
  Eigen::Vector4d x1 = A0_ * x0_ + B0_ * u0;
  if (!s.ok()) {
    // Safe fallback: never push v, a, j further out than limit or previous value.
    const double lim[3] = {config_.v_max, config_.a_max, config_.j_max};
    for (int t = 0; t < 3; ++t) {
      const double bound = std::max(lim[t], std::abs(x0_(1 + t)));
      x1(1 + t) = std::clamp(x1(1 + t), -bound, bound);
    }
  }
  last_state_held_ = !x1.allFinite();
  if (last_state_held_) {
    x1 = x0_;
    x1(3) = 0.0;
    if (s.code != Status::Code::kNonFinite) {
      s = Status::Error(Status::Code::kNonFinite, "mpc: virtual state not finite");
    }
  }
  x_ = x1;
  return s;
}

Status ChainMpc::step(const ConstRef& ref_p) {
  if (!configured_) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: step() before configure()");
  }
  if (ref_p.size() != N_) {
    hold();
    return Status::Error(Status::Code::kInvalidInput, "mpc: reference must have `horizon` samples");
  }
  if (!ref_p.allFinite()) {
    hold();
    return Status::Error(Status::Code::kNonFinite, "mpc: non-finite reference sample");
  }
  x0_ = x_;
  rp_ = ref_p;
  return advance(false);
}

Status ChainMpc::step(const ConstRef& ref_p, const ConstRef& ref_v) {
  if (!configured_) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: step() before configure()");
  }
  if (ref_p.size() != N_ || ref_v.size() != N_) {
    hold();
    return Status::Error(Status::Code::kInvalidInput, "mpc: reference must have `horizon` samples");
  }
  if (!ref_p.allFinite() || !ref_v.allFinite()) {
    hold();
    return Status::Error(Status::Code::kNonFinite, "mpc: non-finite reference sample");
  }
  x0_ = x_;
  rp_ = ref_p;
  rv_ = ref_v;
  return advance(true);
}

Status ChainMpc::hold() {
  if (!configured_) {
    return Status::Error(Status::Code::kInvalidInput, "mpc: step() before configure()");
  }
  x0_ = x_;
  rp_.setConstant(x0_(0));
  return advance(false);
}

}  // namespace apfsim::control
