#include "planning/path/cubic_spline_path.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace apfsim::planning {

namespace {

// Second derivatives M_k at the knots of the spline through y with interval
// lengths h. Natural end M_n = 0; natural start M_0 = 0, or clamped start
// q'(0) = D when start_tangent points at D. Interior rows (k = 1..n-1):
//   h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1}
//       = 6 [ (y_{k+1} - y_k) / h_k - (y_k - y_{k-1}) / h_{k-1} ]
// and the clamped start's row 0 (from c_1 of segment 0 equal to D):
//   2 h_0 M_0 + h_0 M_1 = 6 [ (y_1 - y_0) / h_0 - D ].
// Strictly diagonally dominant tridiagonal system: Thomas algorithm.
std::vector<Vec3> second_derivatives(const std::vector<Vec3>& y, const std::vector<double>& h,
                                     const Vec3* start_tangent) {
  const size_t n = h.size();
  std::vector<Vec3> M(n + 1, Vec3::Zero());
  const size_t first = start_tangent ? 0 : 1;  // the first unknown M_k
  if (n < first + 1) return M;
  const size_t m = n - first;  // unknowns M_first .. M_{n-1}
  std::vector<double> sub(m, 0.0), diag(m), upper(m, 0.0);
  std::vector<Vec3> rhs(m);
  for (size_t r = 0; r < m; ++r) {
    const size_t k = r + first;
    if (k == 0) {
      diag[r] = 2.0 * h[0];
      upper[r] = h[0];
      rhs[r] = 6.0 * ((y[1] - y[0]) / h[0] - *start_tangent);
    } else {
      sub[r] = h[k - 1];
      diag[r] = 2.0 * (h[k - 1] + h[k]);
      upper[r] = h[k];
      rhs[r] = 6.0 * ((y[k + 1] - y[k]) / h[k] - (y[k] - y[k - 1]) / h[k - 1]);
    }
  }
  for (size_t r = 1; r < m; ++r) {
    const double w = sub[r] / diag[r - 1];
    diag[r] -= w * upper[r - 1];
    rhs[r] -= w * rhs[r - 1];
  }
  M[first + m - 1] = rhs[m - 1] / diag[m - 1];  // M_n = 0 closes the last row
  for (size_t r = m - 1; r-- > 0;) M[first + r] = (rhs[r] - upper[r] * M[first + r + 1]) / diag[r];
  return M;
}

}  // namespace

Status CubicSplinePath::fit(const std::vector<Vec3>& points_W_m, CubicSplinePath* out) {
  return fit_impl(points_W_m, nullptr, out);
}

Status CubicSplinePath::fit(const std::vector<Vec3>& points_W_m, const Vec3& start_tangent, CubicSplinePath* out) {
  if (!start_tangent.allFinite()) {
    return Status::Error(Status::Code::kNonFinite, "CubicSplinePath::fit: the start tangent is not finite");
  }
  return fit_impl(points_W_m, &start_tangent, out);
}

Status CubicSplinePath::fit_impl(const std::vector<Vec3>& points_W_m, const Vec3* start_tangent,
                                 CubicSplinePath* out) {
  if (out == nullptr) return Status::Error(Status::Code::kInvalidInput, "CubicSplinePath::fit: null output");
  if (points_W_m.empty()) {
    return Status::Error(Status::Code::kInvalidInput, "CubicSplinePath::fit: need at least one point");
  }
  for (size_t i = 0; i < points_W_m.size(); ++i) {
    if (!points_W_m[i].allFinite()) {
      return Status::Error(Status::Code::kNonFinite,
                           "CubicSplinePath::fit: point " + std::to_string(i) + " is not finite");
    }
  }

  CubicSplinePath path;
  path.points_.reserve(points_W_m.size());
  path.knots_.reserve(points_W_m.size());
  path.points_.push_back(points_W_m.front());
  path.knots_.push_back(0.0);
  for (size_t i = 1; i < points_W_m.size(); ++i) {
    const double h = (points_W_m[i] - path.points_.back()).norm();
    if (h <= kDuplicateTolerance_m) continue;  // zero-length segment
    path.points_.push_back(points_W_m[i]);
    path.knots_.push_back(path.knots_.back() + h);
  }

  const size_t n = path.points_.size() - 1;  // number of segments
  if (n == 0) {
    *out = std::move(path);
    return Status::Ok();
  }

  const std::vector<Vec3>& y = path.points_;
  std::vector<double> h(n);
  for (size_t k = 0; k < n; ++k) h[k] = path.knots_[k + 1] - path.knots_[k];

  const std::vector<Vec3> M = second_derivatives(y, h, start_tangent);
  path.segments_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    Segment& seg = path.segments_[k];
    seg.c[0] = y[k];
    seg.c[1] = (y[k + 1] - y[k]) / h[k] - h[k] * (2.0 * M[k] + M[k + 1]) / 6.0;
    seg.c[2] = 0.5 * M[k];
    seg.c[3] = (M[k + 1] - M[k]) / (6.0 * h[k]);
  }
  *out = std::move(path);
  return Status::Ok();
}

int CubicSplinePath::segment_index(double s) const {
  // Largest k with knots_[k] <= s, limited to the last segment.
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), s);
  int k = static_cast<int>(it - knots_.begin()) - 1;
  const int last = static_cast<int>(segments_.size()) - 1;
  return std::clamp(k, 0, last);
}

void CubicSplinePath::eval(double s, Vec3* q, Vec3* dq, Vec3* ddq) const {
  if (segments_.empty()) {
    if (q) *q = points_.empty() ? Vec3::Zero() : points_.front();
    if (dq) *dq = Vec3::Zero();
    if (ddq) *ddq = Vec3::Zero();
    return;
  }
  const double L = knots_.back();
  if (!(s > 0.0)) s = 0.0;  // also maps NaN to 0
  if (s > L) s = L;
  const int k = segment_index(s);
  const Segment& g = segments_[static_cast<size_t>(k)];
  const double t = s - knots_[static_cast<size_t>(k)];
  if (q) {
    if (s == 0.0) {
      *q = points_.front();
    } else if (s == L) {
      *q = points_.back();
    } else {
      *q = g.c[0] + t * (g.c[1] + t * (g.c[2] + t * g.c[3]));
    }
  }
  if (dq) *dq = g.c[1] + t * (2.0 * g.c[2] + t * 3.0 * g.c[3]);
  if (ddq) *ddq = 2.0 * g.c[2] + t * 6.0 * g.c[3];
}

Vec3 CubicSplinePath::position(double s) const {
  Vec3 q;
  eval(s, &q, nullptr, nullptr);
  return q;
}

Vec3 CubicSplinePath::d1(double s) const {
  Vec3 dq;
  eval(s, nullptr, &dq, nullptr);
  return dq;
}

Vec3 CubicSplinePath::d2(double s) const {
  Vec3 ddq;
  eval(s, nullptr, nullptr, &ddq);
  return ddq;
}

Vec3 CubicSplinePath::d3(double s) const {
  if (segments_.empty()) return Vec3::Zero();
  const double L = knots_.back();
  if (!(s > 0.0)) s = 0.0;
  if (s > L) s = L;
  return 6.0 * segments_[static_cast<size_t>(segment_index(s))].c[3];
}

double CubicSplinePath::arc_length_m() const {
  // 5-point Gauss-Legendre on 8 sub-intervals per segment.
  static constexpr double kX[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                   0.9061798459386640};
  static constexpr double kW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                   0.4786286704993665, 0.2369268850561891};
  constexpr int kSub = 8;
  double total = 0.0;
  for (size_t k = 0; k < segments_.size(); ++k) {
    const double a = knots_[k];
    const double h = (knots_[k + 1] - a) / kSub;
    for (int j = 0; j < kSub; ++j) {
      const double mid = a + (j + 0.5) * h;
      for (int g = 0; g < 5; ++g) total += 0.5 * h * kW[g] * d1(mid + 0.5 * h * kX[g]).norm();
    }
  }
  return total;
}

double CubicSplinePath::segment_gap2(size_t k, const Vec3& p) const {
  // The curve lies in the hull of its Bernstein control points on [0, h]:
  // b0 = c0, b1 = c0 + c1 h/3, b2 = c0 + 2 c1 h/3 + c2 h^2/3,
  // b3 = c0 + c1 h + c2 h^2 + c3 h^3.
  const std::array<Vec3, 4>& c = segments_[k].c;
  const double h = knots_[k + 1] - knots_[k];
  const std::array<Vec3, 4> b = {c[0], c[0] + c[1] * (h / 3.0), c[0] + c[1] * (2.0 * h / 3.0) + c[2] * (h * h / 3.0),
                                 c[0] + c[1] * h + c[2] * (h * h) + c[3] * (h * h * h)};
  Vec3 lo = b[0], hi = b[0];
  for (const Vec3& q : b) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  // Rounding of the control points and of the samples' positions: far
  // below 1e-9 of the magnitudes.
  const double slack = 1e-9 * (1.0 + std::max({p.cwiseAbs().maxCoeff(), lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()}));
  double g2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double g = std::max({0.0, lo[a] - p[a], p[a] - hi[a]}) - slack;
    if (g > 0.0) g2 += g * g;
  }
  return g2;
}

int CubicSplinePath::samples(size_t k) const {
  return std::clamp(static_cast<int>(std::ceil((knots_[k + 1] - knots_[k]) / 0.25)), 16, 400);
}

double CubicSplinePath::sample(size_t k, int j, int n) const {
  const double a = knots_[k];
  return (j == n) ? knots_[k + 1] : a + j * ((knots_[k + 1] - a) / n);
}

double CubicSplinePath::nearest_box_sample_d2(const Vec3& p) const {
  size_t k_near = 0;
  double gap_near = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < segments_.size(); ++k) {
    const double g2 = segment_gap2(k, p);
    if (g2 < gap_near) {
      gap_near = g2;
      k_near = k;
    }
  }
  double bound = std::numeric_limits<double>::infinity();
  const int n = samples(k_near);
  for (int j = 0; j <= n; ++j) bound = std::min(bound, (position(sample(k_near, j, n)) - p).squaredNorm());
  return bound;
}

double CubicSplinePath::distance_to_path_m(const Vec3& p, double* s_nearest, bool skip_far_segments) const {
  if (segments_.empty()) {
    if (s_nearest) *s_nearest = 0.0;
    return points_.empty() ? std::numeric_limits<double>::infinity() : (p - points_.front()).norm();
  }
  double best_d2 = std::numeric_limits<double>::infinity();
  double best_s = 0.0;
  auto consider = [&](double s) {
    const double d2 = (position(s) - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s;
    }
  };
  // g(s) = q'(s) . (q(s) - p) is half the derivative of the squared distance.
  auto g_of = [&](double s, double* dg) {
    Vec3 q, dq, ddq;
    eval(s, &q, &dq, &ddq);
    const Vec3 e = q - p;
    if (dg) *dg = dq.squaredNorm() + ddq.dot(e);
    return dq.dot(e);
  };
  // Refine a minimum bracketed by [lo, hi] with g(lo) <= 0 <= g(hi).
  auto refine = [&](double lo, double hi) {
    double g_lo = g_of(lo, nullptr);
    const double g_hi = g_of(hi, nullptr);
    if (!(g_lo <= 0.0 && g_hi >= 0.0)) return;
    double s = 0.5 * (lo + hi);
    for (int it = 0; it < 50 && hi - lo > 1e-13; ++it) {
      double dg = 0.0;
      const double g = g_of(s, &dg);
      if (g == 0.0) break;
      if (g < 0.0) {
        lo = s;
        g_lo = g;
      } else {
        hi = s;
      }
      double next = (dg > 0.0) ? s - g / dg : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
      if (std::abs(next - s) < 1e-14) {
        s = next;
        break;
      }
      s = next;
    }
    consider(s);
  };

  // A segment whose box is farther than a sample already seen cannot hold
  // the nearest candidate: skipping it leaves the result as it is, bit for
  // bit (the samples are candidates, so the final best is at most the bound).
  const size_t m = segments_.size();
  const bool skip = skip_far_segments && m > 1;
  const double bound = skip ? nearest_box_sample_d2(p) : std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < m; ++k) {
    if (skip && segment_gap2(k, p) > bound) continue;
    const int n = samples(k);
    double prev_s = knots_[k];
    double prev_g = g_of(prev_s, nullptr);
    consider(prev_s);
    for (int j = 1; j <= n; ++j) {
      const double s = sample(k, j, n);
      const double g = g_of(s, nullptr);
      consider(s);
      if (prev_g <= 0.0 && g >= 0.0) refine(prev_s, s);  // local minimum inside [prev_s, s]
      prev_s = s;
      prev_g = g;
    }
  }
  if (s_nearest) *s_nearest = best_s;
  return std::sqrt(best_d2);
}

}  // namespace apfsim::planning
