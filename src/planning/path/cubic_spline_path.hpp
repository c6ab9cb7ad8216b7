// Geometric path for apfsim: a C2 natural cubic spline through a list of
// points, parameterised by s with knots at the cumulative chord length.
//
//   * knots s_0 = 0, s_k = s_{k-1} + |p_k - p_{k-1}|, L = s_n (total chord
//     length). s is NOT arc length in general (it is for two points: the
//     path is then the exact straight line with |dq/ds| = 1).
//   * natural end conditions: q''(0) = q''(L) = 0; or, for a path that
//     starts in motion, a clamped start q'(0) = D and a natural end.
//   * consecutive duplicates (closer than kDuplicateTolerance_m) are dropped;
//     one distinct point gives a zero-length path that stays at the point.
//
// Evaluation clamps s to [0, L]; position(0) and position(L) return the first
// and last fitted points bit-exactly.
#pragma once

#include "core/types.hpp"

#include <array>
#include <vector>

namespace apfsim::planning {

class CubicSplinePath {
 public:
  // Consecutive input points closer than this are treated as one point.
  static constexpr double kDuplicateTolerance_m = 1e-9;

  CubicSplinePath() = default;

  // Fits the spline through points_W_m (start first). Fails (out untouched)
  // on an empty list, a non-finite coordinate or a null `out`.
  static Status fit(const std::vector<Vec3>& points_W_m, CubicSplinePath* out);
  // Same, with a clamped start: q'(0) = start_tangent (natural end). With a
  // unit tangent, a path speed sd at s = 0 is the velocity sd start_tangent
  // (a re-plan from a moving vehicle). Fails on a non-finite tangent.
  static Status fit(const std::vector<Vec3>& points_W_m, const Vec3& start_tangent, CubicSplinePath* out);

  // Parameter range [0, L] (sum of chord lengths of the distinct points).
  double length_m() const { return knots_.empty() ? 0.0 : knots_.back(); }
  // True geometric arc length of the curve (Gauss-Legendre quadrature).
  double arc_length_m() const;

  Vec3 position(double s) const;
  Vec3 d1(double s) const;  // dq/ds
  Vec3 d2(double s) const;  // d2q/ds2
  Vec3 d3(double s) const;  // d3q/ds3 (piecewise constant)
  // Position and the first two derivatives in one segment lookup.
  void eval(double s, Vec3* q, Vec3* dq, Vec3* ddq) const;

  // Euclidean distance from p to the nearest point of the curve: dense
  // sampling of every segment, then a safeguarded Newton refinement of each
  // sampled local minimum (accurate to ~1e-9 m). `s_nearest` optional.
  double distance_to_path_m(const Vec3& p, double* s_nearest = nullptr) const {
    return distance_to_path_m(p, s_nearest, true);
  }
  // The same search; with skip_far_segments (the default above) the
  // segments whose control-point box is farther than a sample of the
  // nearest-box segment are not sampled. Both give the same result, bit for
  // bit (the skipped samples could not win).
  double distance_to_path_m(const Vec3& p, double* s_nearest, bool skip_far_segments) const;

  const std::vector<double>& knots_m() const { return knots_; }
  const std::vector<Vec3>& points_m() const { return points_; }  // deduplicated
  int num_segments() const { return static_cast<int>(segments_.size()); }
  bool empty() const { return points_.empty(); }

 private:
  // q(s) = c[0] + c[1] t + c[2] t^2 + c[3] t^3 with t = s - knots_[k].
  struct Segment {
    std::array<Vec3, 4> c;
  };

  int segment_index(double s) const;  // s already clamped
  // A lower bound on the squared distance from p to segment k (its
  // control-point box, less a rounding slack) [m^2].
  double segment_gap2(size_t k, const Vec3& p) const;
  // distance_to_path_m's samples of segment k: s_j, j = 0..samples(k) (the
  // last one its end knot).
  int samples(size_t k) const;
  double sample(size_t k, int j, int n) const;
  // The smallest squared distance from p over the samples of the segment
  // whose box is nearest [m^2]: no candidate of a segment whose box is
  // farther can win (distance_to_path_m skips it).
  double nearest_box_sample_d2(const Vec3& p) const;
  static Status fit_impl(const std::vector<Vec3>& points_W_m, const Vec3* start_tangent, CubicSplinePath* out);

  std::vector<Vec3> points_;
  std::vector<double> knots_;
  std::vector<Segment> segments_;
};

}  // namespace apfsim::planning
