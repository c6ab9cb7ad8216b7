#include "control/qp/dense_qp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace apfsim::control {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool all_finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

// Over the pairs (l_i, u_i): *nan if any is NaN, *crossed if any l_i > u_i.
// One branch-free pass (it runs for every solve of every chain at 100 Hz).
void check_pairs(const Eigen::VectorXd& l, const Eigen::VectorXd& u, bool* nan, bool* crossed) {
  const double* a = l.data();
  const double* b = u.data();
  const Eigen::Index n = l.size();
  bool nn = false, c = false;
  Eigen::Index i = 0;
#if defined(__SSE2__)
  // Two pairs at a time: unordered (a NaN in either) and a > b (false with a NaN).
  __m128d vn = _mm_setzero_pd(), vc = _mm_setzero_pd();
  for (; i + 2 <= n; i += 2) {
    const __m128d x = _mm_loadu_pd(a + i), y = _mm_loadu_pd(b + i);
    vn = _mm_or_pd(vn, _mm_cmpunord_pd(x, y));
    vc = _mm_or_pd(vc, _mm_cmpgt_pd(x, y));
  }
  nn = _mm_movemask_pd(vn) != 0;
  c = _mm_movemask_pd(vc) != 0;
#endif
  for (; i < n; ++i) {
    nn |= (static_cast<int>(std::isnan(a[i])) | static_cast<int>(std::isnan(b[i]))) != 0;
    c |= a[i] > b[i];
  }
  *nan = *nan || nn;
  *crossed = *crossed || c;
}
}  // namespace

Status DenseQpSolver::setup(const Eigen::MatrixXd& H, const Eigen::MatrixXd& A,
                            const QpSettings& settings) {
  n_ = 0;
  mA_ = 0;
  k_ = 0;
  warm_.clear();
  factor_valid_ = false;
  if (H.rows() == 0 || H.rows() != H.cols()) {
    return Status::Error(Status::Code::kInvalidInput, "qp: H must be square and non-empty");
  }
  if (A.rows() > 0 && A.cols() != H.rows()) {
    return Status::Error(Status::Code::kInvalidInput, "qp: A must have as many columns as H");
  }
  if (!all_finite(H) || !all_finite(A)) {
    return Status::Error(Status::Code::kNonFinite, "qp: H or A not finite");
  }
  if (settings.max_iterations < 1 || !(settings.primal_tolerance > 0.0) ||
      !(settings.dependency_tolerance > 0.0)) {
    return Status::Error(Status::Code::kInvalidInput, "qp: invalid settings");
  }
  const int n = static_cast<int>(H.rows());
  const int mA = static_cast<int>(A.rows());
  const double hnorm = H.cwiseAbs().maxCoeff();
  if ((H - H.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, hnorm)) {
    return Status::Error(Status::Code::kInvalidInput, "qp: H is not symmetric");
  }
  H_ = 0.5 * (H + H.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(H_);
  if (llt.info() != Eigen::Success) {
    return Status::Error(Status::Code::kInvalidInput, "qp: H is not positive definite");
  }
  Hinv_ = llt.solve(Eigen::MatrixXd::Identity(n, n));
  Hinv_ = (0.5 * (Hinv_ + Hinv_.transpose())).eval();
  if (!Hinv_.allFinite()) {
    return Status::Error(Status::Code::kNonFinite, "qp: H inverse not finite");
  }

  row_scale_A_.resize(mA);
  A_.resize(mA, n);
  for (int i = 0; i < mA; ++i) {
    const double nrm = A.row(i).norm();
    if (!(nrm > 0.0)) {
      return Status::Error(Status::Code::kInvalidInput, "qp: A has a zero row");
    }
    row_scale_A_(i) = 1.0 / nrm;
    A_.row(i) = A.row(i) * row_scale_A_(i);
  }
  MA_ = Hinv_ * A_.transpose();
  A_product_.setup(A_);

  settings_ = settings;
  n_ = n;
  mA_ = mA;
  const int m = n + mA;
  warm_.reserve(n);
  act_row_.assign(n, 0);
  act_side_.assign(n, 0);
  in_active_.assign(m, 0);
  mu_.setZero(n);
  L_.setZero(n, n);
  x_.setZero(n);
  x0_.setZero(n);
  z_.setZero(n);
  mp_.setZero(n);
  v_.setZero(n);
  l_.setZero(n);
  r_.setZero(n);
  w_.setZero(n);
  sA_.setZero(mA);
  lo_.setZero(m);
  hi_.setZero(m);
  return Status::Ok();
}

double DenseQpSolver::row_dot(int row, const Eigen::Ref<const Eigen::VectorXd>& v) const {
  return row < n_ ? v(row) : A_.row(row - n_).dot(v);
}

double DenseQpSolver::beta(int row, int side) const { return side > 0 ? hi_(row) : -lo_(row); }

double DenseQpSolver::compute_add_direction(int row, int side, double* gpp_out) {
  mp_.noalias() = static_cast<double>(side) * hinv_row(row);
  for (int a = 0; a < k_; ++a) {
    v_(a) = static_cast<double>(act_side_[a]) * row_dot(act_row_[a], mp_);
  }
  auto l = l_.head(k_);
  l = v_.head(k_);
  auto Lk = L_.topLeftCorner(k_, k_);
  if (k_ > 0) Lk.triangularView<Eigen::Lower>().solveInPlace(l);
  auto r = r_.head(k_);
  r = l;
  if (k_ > 0) Lk.triangularView<Eigen::Lower>().transpose().solveInPlace(r);
  const double gpp = static_cast<double>(side) * row_dot(row, mp_);
  *gpp_out = gpp;
  return gpp - l.squaredNorm();
}

void DenseQpSolver::append_active(int row, int side, double curvature, double mu) {
  // New last row of the Cholesky factor: [l' sqrt(curvature)].
  for (int c = 0; c < k_; ++c) L_(k_, c) = l_(c);
  L_(k_, k_) = std::sqrt(curvature);
  eqp_current_ = false;
  act_row_[k_] = row;
  act_side_[k_] = side;
  mu_(k_) = mu;
  in_active_[row] = 1;
  ++k_;
}

void DenseQpSolver::remove_active(int pos) {
  eqp_current_ = false;
  const int k = k_;
  const int q = k - 1 - pos;  // size of the trailing block after removal
  for (int j = 0; j < q; ++j) w_(j) = L_(pos + 1 + j, pos);
  for (int i = pos + 1; i < k; ++i) {
    for (int c = 0; c < pos; ++c) L_(i - 1, c) = L_(i, c);
    for (int c = pos + 1; c <= i; ++c) L_(i - 1, c - 1) = L_(i, c);
  }
  // Rank-one update of the trailing block: L33 L33' + w w'.
  for (int j = 0; j < q; ++j) {
    const int jj = pos + j;
    const double Ljj = L_(jj, jj);
    const double wj = w_(j);
    const double rr = std::hypot(Ljj, wj);
    const double c = rr / Ljj;
    const double s = wj / Ljj;
    L_(jj, jj) = rr;
    for (int i = j + 1; i < q; ++i) {
      const int ii = pos + i;
      L_(ii, jj) = (L_(ii, jj) + s * w_(i)) / c;
      w_(i) = c * w_(i) - s * L_(ii, jj);
    }
  }
  in_active_[act_row_[pos]] = 0;
  for (int a = pos; a < k - 1; ++a) {
    act_row_[a] = act_row_[a + 1];
    act_side_[a] = act_side_[a + 1];
    mu_(a) = mu_(a + 1);
  }
  --k_;
}

void DenseQpSolver::solve_working_set_eqp() {
  // S mu = N_W' x0 - beta_W ;  x = x0 - sum_a mu_a m_a
  for (int a = 0; a < k_; ++a) {
    const int s = act_side_[a];
    mu_(a) = static_cast<double>(s) * row_dot(act_row_[a], x0_) - beta(act_row_[a], s);
  }
  if (k_ > 0) {
    auto mu = mu_.head(k_);
    auto Lk = L_.topLeftCorner(k_, k_);
    Lk.triangularView<Eigen::Lower>().solveInPlace(mu);
    Lk.triangularView<Eigen::Lower>().transpose().solveInPlace(mu);
  }
  x_ = x0_;
  for (int a = 0; a < k_; ++a) {
    x_.noalias() -= (mu_(a) * static_cast<double>(act_side_[a])) * hinv_row(act_row_[a]);
  }
  eqp_current_ = true;
}

void DenseQpSolver::refine_working_set_eqp(const Eigen::VectorXd& g) {
  eqp_current_ = false;
  // Residuals r1 = H x + g + N mu, r2 = N' x - beta; correction
  //   dmu = S^-1 (r2 - N' H^-1 r1),  dx = -H^-1 (r1 + N dmu).
  z_.noalias() = H_ * x_;
  z_ += g;
  for (int a = 0; a < k_; ++a) {
    const int row = act_row_[a];
    const double c = mu_(a) * static_cast<double>(act_side_[a]);
    if (row < n_) {
      z_(row) += c;
    } else {
      z_.noalias() += c * A_.row(row - n_).transpose();
    }
  }
  mp_.noalias() = Hinv_ * z_;  // H^-1 r1
  for (int a = 0; a < k_; ++a) {
    const int row = act_row_[a];
    const double s = static_cast<double>(act_side_[a]);
    r_(a) = (s * row_dot(row, x_) - beta(row, act_side_[a])) - s * row_dot(row, mp_);
  }
  if (k_ > 0) {
    auto dmu = r_.head(k_);
    auto Lk = L_.topLeftCorner(k_, k_);
    Lk.triangularView<Eigen::Lower>().solveInPlace(dmu);
    Lk.triangularView<Eigen::Lower>().transpose().solveInPlace(dmu);
  }
  x_ -= mp_;
  for (int a = 0; a < k_; ++a) {
    x_.noalias() -= (r_(a) * static_cast<double>(act_side_[a])) * hinv_row(act_row_[a]);
    mu_(a) += r_(a);
  }
}

void DenseQpSolver::finalize(const Eigen::VectorXd& g, QpResult* result) {
  result->x = x_;
  result->active_rows = k_;
  if (!settings_.report_dual_and_objective) {
    result->y_box.resize(0);
    result->y_A.resize(0);
    result->objective = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  result->y_box.setZero(n_);
  result->y_A.setZero(mA_);
  for (int a = 0; a < k_; ++a) {
    const int row = act_row_[a];
    const double y = static_cast<double>(act_side_[a]) * mu_(a);
    if (row < n_) {
      result->y_box(row) = y;
    } else {
      result->y_A(row - n_) = y * row_scale_A_(row - n_);
    }
  }
  z_.noalias() = H_ * x_;
  result->objective = 0.5 * x_.dot(z_) + g.dot(x_);
}

// Per-solve messages are at most 15 characters: they fit std::string's small
// buffer, so even failing solves do not allocate.
Status DenseQpSolver::check_solve_inputs(const Eigen::VectorXd& g, const Eigen::VectorXd& lb,
                                         const Eigen::VectorXd& ub, const Eigen::VectorXd& lA,
                                         const Eigen::VectorXd& uA) const {
  if (n_ == 0) return Status::Error(Status::Code::kInvalidInput, "qp: not set up");
  if (g.size() != n_ || lb.size() != n_ || ub.size() != n_ || lA.size() != mA_ ||
      uA.size() != mA_) {
    return Status::Error(Status::Code::kInvalidInput, "qp: bad sizes");
  }
  bool nan = !g.allFinite(), crossed_b = false, crossed_A = false;
  check_pairs(lb, ub, &nan, &crossed_b);
  check_pairs(lA, uA, &nan, &crossed_A);
  // The order of the checks: a NaN anywhere first, then the bounds, then the rows.
  if (nan) return Status::Error(Status::Code::kNonFinite, "qp: NaN input");
  if (crossed_b) return Status::Error(Status::Code::kInfeasible, "qp: lb > ub");
  if (crossed_A) return Status::Error(Status::Code::kInfeasible, "qp: lA > uA");
  return Status::Ok();
}

void DenseQpSolver::set_bounds(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                               const Eigen::VectorXd& lA, const Eigen::VectorXd& uA) {
  lo_.head(n_) = lb;
  hi_.head(n_) = ub;
  lo_.tail(mA_) = lA.cwiseProduct(row_scale_A_);
  hi_.tail(mA_) = uA.cwiseProduct(row_scale_A_);
}

void DenseQpSolver::start_working_set(bool warm_start) {
  if (warm_start && factor_valid_) {
    // The working set of the previous solve is still factored (S depends on
    // W only): keep it, minus rows whose active side is now unbounded.
    for (int a = k_ - 1; a >= 0; --a) {
      if (!std::isfinite(beta(act_row_[a], act_side_[a]))) remove_active(a);
    }
    return;
  }
  for (int a = 0; a < k_; ++a) in_active_[act_row_[a]] = 0;
  k_ = 0;
  if (!warm_start) return;
  // Factor the given working set (skipping invalid or dependent rows).
  const double dep_tol = settings_.dependency_tolerance;
  const int m = n_ + mA_;
  for (const ActiveRow& w : warm_) {
    if (k_ >= n_) break;
    if (w.row < 0 || w.row >= m || (w.side != 1 && w.side != -1)) continue;
    if (in_active_[w.row]) continue;
    if (!std::isfinite(beta(w.row, w.side))) continue;
    double gpp = 0.0;
    const double curv = compute_add_direction(w.row, w.side, &gpp);
    if (!(curv > dep_tol * gpp)) continue;
    append_active(w.row, w.side, curv, 0.0);
  }
}

int DenseQpSolver::make_dual_feasible() {
  int drops = 0;
  while (k_ > 0) {
    solve_working_set_eqp();
    int worst = -1;
    double worst_mu = 0.0;
    for (int a = 0; a < k_; ++a) {
      if (mu_(a) < worst_mu) {
        worst_mu = mu_(a);
        worst = a;
      }
    }
    if (worst < 0) break;
    remove_active(worst);
    ++drops;
  }
  if (k_ == 0) {
    x_ = x0_;  // what solve_working_set_eqp gives an empty working set
    eqp_current_ = true;
  }
  return drops;
}

bool DenseQpSolver::most_violated_row(int* row, int* side) {
  if (mA_ > 0) A_product_.apply(A_, x_, &sA_);
  const double tol = settings_.primal_tolerance;
  const bool rel = settings_.select_relative_to_range;
  ViolatedRow best;
  // Box rows compare x, general rows A x; rows in increasing order.
  scan_violations(x_.data(), 0, n_, tol, rel, &best);
  scan_violations(sA_.data(), n_, mA_, tol, rel, &best);
  *row = best.row;
  *side = best.side;
  return best.row >= 0;
}

// Rows first..first+count-1 with values s[0..count-1], in order: the row
// outside the working set whose violation (scaled by 1 / range when `rel`)
// is largest, where it beats *best. With SSE2 the rows are first tested two
// at a time for a violation beyond tol (almost none has one); the rows that
// have one take the scalar rule, in order, so the pick is the same.
void DenseQpSolver::scan_violations(const double* s, int first, int count, double tol, bool rel,
                                    ViolatedRow* best) const {
  const double* hi = hi_.data() + first;
  const double* lo = lo_.data() + first;
  auto consider = [&](int j) {
    const int i = first + j;
    if (in_active_[static_cast<size_t>(i)]) return;
    const double up = s[j] - hi[j];
    const double dn = lo[j] - s[j];
    if (up <= tol && dn <= tol) return;
    double w = 1.0;
    if (rel) {
      const double range = hi[j] - lo[j];
      if (std::isfinite(range)) w = 1.0 / std::max(range, 1e-9);
    }
    if (up > tol && up * w > best->value) {
      *best = ViolatedRow{i, 1, up * w};
    } else if (dn > tol && dn * w > best->value) {
      *best = ViolatedRow{i, -1, dn * w};
    }
  };
  int j = 0;
#if defined(__SSE2__)
  const __m128d vtol = _mm_set1_pd(tol);
  for (; j + 2 <= count; j += 2) {
    const __m128d v = _mm_loadu_pd(s + j);
    const __m128d up = _mm_sub_pd(v, _mm_loadu_pd(hi + j));
    const __m128d dn = _mm_sub_pd(_mm_loadu_pd(lo + j), v);
    const int m = _mm_movemask_pd(_mm_or_pd(_mm_cmpgt_pd(up, vtol), _mm_cmpgt_pd(dn, vtol)));
    if (m == 0) continue;  // neither row is violated beyond tol (nor NaN: consider skips those too)
    if (m & 1) consider(j);
    if (m & 2) consider(j + 1);
  }
#endif
  for (; j < count; ++j) consider(j);
}

int DenseQpSolver::blocking_working_row(double* t2) const {
  *t2 = kInf;
  int drop = -1;
  for (int a = 0; a < k_; ++a) {
    if (r_(a) > 1e-12) {
      const double ratio = mu_(a) / r_(a);
      if (ratio < *t2) {
        *t2 = ratio;
        drop = a;
      }
    }
  }
  return drop;
}

void DenseQpSolver::take_step(bool primal, double t) {
  eqp_current_ = false;
  if (primal) {
    // z = -(m_p - M_W r)
    z_ = -mp_;
    for (int a = 0; a < k_; ++a) {
      z_.noalias() += (r_(a) * static_cast<double>(act_side_[a])) * hinv_row(act_row_[a]);
    }
    x_.noalias() += t * z_;
  }
  for (int a = 0; a < k_; ++a) mu_(a) = std::max(0.0, mu_(a) - t * r_(a));
}

Status DenseQpSolver::add_violated_row(int p, int sp, int* iterations) {
  const int max_it = settings_.max_iterations;
  const double dep_tol = settings_.dependency_tolerance;
  double mu_p = 0.0;
  while (true) {
    double gpp = 0.0;
    const double curv = compute_add_direction(p, sp, &gpp);
    const double viol = static_cast<double>(sp) * row_dot(p, x_) - beta(p, sp);
    const bool dependent = !(curv > dep_tol * gpp) || k_ >= n_;
    const double t1 = dependent ? kInf : std::max(0.0, viol) / curv;
    double t2 = kInf;
    const int drop = blocking_working_row(&t2);
    if (!std::isfinite(t1) && drop < 0) {
      return Status::Error(Status::Code::kInfeasible, "qp: infeasible");
    }
    const bool full = t1 <= t2;
    const double t = full ? t1 : t2;
    take_step(!dependent, t);
    mu_p += t;
    ++*iterations;
    if (full) {
      append_active(p, sp, curv, mu_p);
      return Status::Ok();
    }
    remove_active(drop);
    if (*iterations >= max_it) {
      return Status::Error(Status::Code::kNotConverged, "qp: iter limit");
    }
  }
}

Status DenseQpSolver::primal_iterations(int* iterations) {
  while (true) {
    int p = -1;
    int sp = 0;
    if (!most_violated_row(&p, &sp)) return Status::Ok();  // primal feasible: optimal
    if (!x_.allFinite()) return Status::Error(Status::Code::kNonFinite, "qp: not finite");
    if (*iterations >= settings_.max_iterations) {
      return Status::Error(Status::Code::kNotConverged, "qp: iter limit");
    }
    Status status = add_violated_row(p, sp, iterations);
    if (!status.ok()) return status;
  }
}

void DenseQpSolver::polish(const Eigen::VectorXd& g, Status* status) {
  // Clean recomputation of the multipliers and x from the final working set,
  // then iterative refinement of the KKT system with the exact H (the cached
  // inverse carries an error of order cond(H) * eps). When nothing changed
  // since make_dual_feasible's last solve (most warm-started ticks), its mu
  // and x are that recomputation already, bit for bit.
  if (!eqp_current_) solve_working_set_eqp();
  for (int it = 0; it < settings_.refinement_steps; ++it) refine_working_set_eqp(g);
  if (!x_.allFinite()) *status = Status::Error(Status::Code::kNonFinite, "qp: not finite");
}

void DenseQpSolver::store_working_set() {
  warm_.clear();
  for (int a = 0; a < k_; ++a) warm_.push_back(ActiveRow{act_row_[a], act_side_[a]});
  factor_valid_ = true;
}

Status DenseQpSolver::solve(const Eigen::VectorXd& g, const Eigen::VectorXd& lb,
                            const Eigen::VectorXd& ub, const Eigen::VectorXd& lA,
                            const Eigen::VectorXd& uA, QpResult* result, bool warm_start) {
  if (result == nullptr) {
    return Status::Error(Status::Code::kInvalidInput, "qp: null result");
  }
  result->iterations = 0;
  Status bad = check_solve_inputs(g, lb, ub, lA, uA);
  if (!bad.ok()) {
    result->status = std::move(bad);
    return result->status;
  }
  set_bounds(lb, ub, lA, uA);
  x0_.noalias() = -Hinv_ * g;
  eqp_current_ = false;
  start_working_set(warm_start);
  // Make the start dual feasible, then add violated rows until none is left.
  int iterations = make_dual_feasible();
  Status status = primal_iterations(&iterations);
  if (status.ok()) polish(g, &status);
  store_working_set();
  finalize(g, result);
  result->iterations = iterations;
  result->status = status;
  return status;
}

}  // namespace apfsim::control
