// Seeded property sweeps and an independent oracle for TOPP-RA.
#include "planning/toppra/toppra.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace apfsim::planning {
namespace {

struct Case {
  std::vector<Vec3> points;
  AxisLimits limits;
};

// Random waypoint set: 2..max_points points in a 40 x 40 x 14 m box; each
// step goes towards a random point of the box, by a random fraction of the
// way but at least min_spacing_m. Random per-axis limits.
Case random_case(std::mt19937* rng, double min_spacing_m = 2.0, int max_points = 7) {
  std::uniform_int_distribution<int> npts(2, max_points);
  std::uniform_real_distribution<double> uxy(-20, 20), uz(1, 15), uv(0.5, 5.0), ua(0.3, 3.0), frac(0.0, 1.0);
  Case c;
  const int n = npts(*rng);
  while (static_cast<int>(c.points.size()) < n) {
    Vec3 p(uxy(*rng), uxy(*rng), uz(*rng));
    if (!c.points.empty()) {
      const Vec3 d = p - c.points.back();
      if (d.norm() < min_spacing_m) continue;
      p = c.points.back() + d.normalized() * std::max(min_spacing_m, frac(*rng) * d.norm());
    }
    c.points.push_back(p);
  }
  c.limits.v_max_mps = Vec3(uv(*rng), uv(*rng), uv(*rng));
  c.limits.a_max_mps2 = Vec3(ua(*rng), ua(*rng), ua(*rng));
  return c;
}

// Largest |v_j| / v_max_j and |a_j| / a_max_j over samples at rate_hz.
std::pair<double, double> worst_ratios(const Trajectory& traj, const AxisLimits& l, double rate_hz) {
  double wv = 0.0, wa = 0.0;
  for (const TrajectoryPoint& p : traj.sample_uniform(rate_hz)) {
    for (int j = 0; j < 3; ++j) {
      wv = std::max(wv, std::abs(p.v_W_mps[j]) / l.v_max_mps[j]);
      wa = std::max(wa, std::abs(p.a_W_mps2[j]) / l.a_max_mps2[j]);
    }
  }
  return {wv, wa};
}

void check_within_limits(const Vec3& v, const Vec3& a, const AxisLimits& l, double tol, const std::string& where) {
  for (int j = 0; j < 3; ++j) {
    ASSERT_TRUE(std::isfinite(v[j]) && std::isfinite(a[j])) << where;
    EXPECT_LE(std::abs(v[j]), tol * l.v_max_mps[j]) << where << " axis " << j << " v=" << v[j];
    EXPECT_LE(std::abs(a[j]), tol * l.a_max_mps2[j]) << where << " axis " << j << " a=" << a[j];
  }
}

class ToppraSweep : public ::testing::TestWithParam<unsigned> {};

TEST_P(ToppraSweep, RespectsLimitsAndBoundaryConditions) {
  std::mt19937 rng(GetParam());
  for (int trial = 0; trial < 10; ++trial) {
    const Case c = random_case(&rng);
    const std::string tag = "seed " + std::to_string(GetParam()) + " trial " + std::to_string(trial);
    Trajectory traj;
    const Status st = plan_time_optimal(c.points, c.limits, ToppraOptions{}, &traj);
    ASSERT_TRUE(st.ok()) << tag << ": " << st.message;
    const double T = traj.duration_s();
    ASSERT_TRUE(std::isfinite(T) && T > 0.0) << tag;

    // 100 Hz samples.
    const auto samples = traj.sample_uniform(100.0);
    ASSERT_GE(samples.size(), 2u);
    for (const TrajectoryPoint& p : samples) {
      ASSERT_TRUE(p.p_W_m.allFinite() && p.j_W_mps3.allFinite()) << tag;
      check_within_limits(p.v_W_mps, p.a_W_mps2, c.limits, 1.01, tag + " t=" + std::to_string(p.t_s));
    }
    EXPECT_EQ(samples.front().p_W_m, c.points.front()) << tag;
    EXPECT_EQ(samples.back().p_W_m, c.points.back()) << tag;
    EXPECT_EQ(samples.front().v_W_mps, Vec3::Zero()) << tag;
    EXPECT_EQ(samples.back().v_W_mps, Vec3::Zero()) << tag;
    EXPECT_LT(samples[1].v_W_mps.norm(), 0.05 * c.limits.a_max_mps2.maxCoeff()) << tag;  // leaves from rest

    // Grid points, both one-sided accelerations: the interpolation
    // discretisation makes these hold to rounding.
    const CubicSplinePath& path = traj.path();
    const auto& s = traj.grid_s();
    const auto& sd = traj.grid_sd();
    const auto& u = traj.grid_u();
    ASSERT_EQ(sd.front(), 0.0);
    ASSERT_EQ(sd.back(), 0.0);
    for (size_t i = 0; i < u.size(); ++i) {
      for (size_t k : {i, i + 1}) {
        const Vec3 dq = path.d1(s[k]), ddq = path.d2(s[k]);
        check_within_limits(dq * sd[k], dq * u[i] + ddq * (sd[k] * sd[k]), c.limits, 1.0 + 1e-9,
                            tag + " grid " + std::to_string(k));
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, ToppraSweep, ::testing::Values(1u, 2u, 3u, 42u, 1234u));

TEST(ToppraProperties, CloseWaypointsStayWithinOnePercent) {
  // Waypoints down to 0.1 m apart next to 20 m segments: the spline has
  // short, sharply curved pieces that fit inside one grid interval.
  std::mt19937 rng(77);
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const Case c = random_case(&rng, 0.1, 12);
    Trajectory traj;
    ASSERT_TRUE(plan_time_optimal(c.points, c.limits, ToppraOptions{}, &traj).ok()) << trial;
    const auto [wv, wa] = worst_ratios(traj, c.limits, 100.0);
    EXPECT_LE(wv, 1.01) << trial;
    EXPECT_LE(wa, 1.01) << trial;
    worst = std::max({worst, wv, wa});
    EXPECT_EQ(traj.sample(traj.duration_s()).p_W_m, c.points.back()) << trial;
  }
  RecordProperty("worst_ratio", std::to_string(worst));
}

TEST(ToppraProperties, PlainInterpolationOvershootsWhereInteriorPointsDoNot) {
  // Sensitivity check of the sweeps above: without the interior constraint
  // points the same kind of paths overshoot the limits by more than 1 %
  // somewhere (between grid points next to short segments / knots).
  std::mt19937 rng(77);
  double worst_plain = 0.0, worst_full = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const Case c = random_case(&rng, 0.1, 12);
    ToppraOptions plain;
    plain.interior_points = false;
    Trajectory a, b;
    ASSERT_TRUE(plan_time_optimal(c.points, c.limits, plain, &a).ok());
    ASSERT_TRUE(plan_time_optimal(c.points, c.limits, ToppraOptions{}, &b).ok());
    const auto [pv, pa] = worst_ratios(a, c.limits, 100.0);
    const auto [fv, fa] = worst_ratios(b, c.limits, 100.0);
    worst_plain = std::max({worst_plain, pv, pa});
    worst_full = std::max({worst_full, fv, fa});
    // The extra constraints shrink every stage's feasible set, so they can
    // only slow the trajectory down -- up to a grid-level effect: the
    // greedy forward pass is not pointwise maximal where the best reachable
    // x_{i+1} = x + 2 ds (p - q x) decreases with x (2 ds q > 1, i.e. small
    // |q'_j| with large q''_j), which shifts durations by ~1e-5 relative.
    EXPECT_GE(b.duration_s(), a.duration_s() * (1.0 - 1e-4)) << trial;
  }
  EXPECT_GT(worst_plain, 1.01);
  EXPECT_LE(worst_full, 1.01);
}

TEST(ToppraProperties, CoarseGridOf100StaysWithinOnePercent) {
  std::mt19937 rng(100);
  ToppraOptions opt;
  opt.grid_intervals = 100;
  for (int trial = 0; trial < 40; ++trial) {
    const Case c = random_case(&rng, 2.0, 5);
    Trajectory traj;
    ASSERT_TRUE(plan_time_optimal(c.points, c.limits, opt, &traj).ok()) << trial;
    const auto [wv, wa] = worst_ratios(traj, c.limits, 100.0);
    EXPECT_LE(wv, 1.01) << trial;
    EXPECT_LE(wa, 1.01) << trial;
  }
}

// ---------------------------------------------------------------------------
// Oracle: the obvious slow method. On a much finer grid (20000 intervals,
// collocation: constraints only at the left end of each interval), compute
// the backward bound B_k on x = sd^2 by BISECTION on x (the feasible x at a
// grid point form an interval [0, B_k]), then integrate forward with the
// maximal admissible acceleration, clipped by B_{k+1}. No LP, no closed form.
// ---------------------------------------------------------------------------
struct URange {
  double lo, hi;
};

URange accel_range(const Vec3& dq, const Vec3& ddq, double x, const AxisLimits& l) {
  URange r{-1e300, 1e300};
  for (int j = 0; j < 3; ++j) {
    const double a = l.a_max_mps2[j];
    if (std::abs(dq[j]) < 1e-12) {
      if (std::abs(ddq[j] * x) > a) return {1.0, -1.0};
      continue;
    }
    double u1 = (-a - ddq[j] * x) / dq[j], u2 = (a - ddq[j] * x) / dq[j];
    if (u1 > u2) std::swap(u1, u2);
    r.lo = std::max(r.lo, u1);
    r.hi = std::min(r.hi, u2);
  }
  return r;
}

double reference_duration(const CubicSplinePath& path, const AxisLimits& l, int n) {
  const double L = path.length_m();
  const double ds = L / n;
  std::vector<double> B(static_cast<size_t>(n) + 1, 0.0);
  auto vel_bound = [&](const Vec3& dq) {
    double x = 1e300;
    for (int j = 0; j < 3; ++j)
      if (std::abs(dq[j]) > 1e-12) x = std::min(x, std::pow(l.v_max_mps[j] / dq[j], 2));
    return x;
  };
  for (int k = n - 1; k >= 0; --k) {
    const double s = k * ds;
    const Vec3 dq = path.d1(s), ddq = path.d2(s);
    const double Bn = B[static_cast<size_t>(k) + 1];
    auto ok = [&](double x) {
      const URange r = accel_range(dq, ddq, x, l);
      return r.lo <= r.hi && x + 2 * ds * r.lo <= Bn && x + 2 * ds * r.hi >= 0.0;
    };
    double lo = 0.0, hi = vel_bound(dq);
    if (!ok(hi)) {
      hi = std::min(hi, 1e4);
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (ok(mid) ? lo : hi) = mid;
      }
      B[static_cast<size_t>(k)] = lo;
    } else {
      B[static_cast<size_t>(k)] = hi;
    }
  }
  double x = 0.0, T = 0.0;
  for (int k = 0; k < n; ++k) {
    const double s = k * ds;
    const URange r = accel_range(path.d1(s), path.d2(s), x, l);
    const double xn = std::max(0.0, std::min(B[static_cast<size_t>(k) + 1], x + 2 * ds * r.hi));
    T += 2 * ds / (std::sqrt(x) + std::sqrt(xn));
    x = xn;
  }
  return T;
}

TEST(ToppraOracle, AgreesWithBruteForceIntegrationWithinHalfPercent) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 6; ++trial) {
    const Case c = random_case(&rng);
    CubicSplinePath path;
    ASSERT_TRUE(CubicSplinePath::fit(c.points, &path).ok());
    Trajectory traj;
    ASSERT_TRUE(plan_time_optimal(path, c.limits, ToppraOptions{}, &traj).ok());
    const double ref = reference_duration(path, c.limits, 20000);
    EXPECT_NEAR(traj.duration_s(), ref, 5e-3 * ref) << "trial " << trial << " points " << c.points.size();
  }
}

TEST(ToppraOracle, ReferenceReproducesClosedForm) {
  // The oracle itself is checked against the 17 s straight line.
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit({Vec3(0, 0, 0), Vec3(30, 0, 0)}, &path).ok());
  AxisLimits l;
  l.v_max_mps = Vec3::Constant(2.0);
  l.a_max_mps2 = Vec3::Constant(1.0);
  EXPECT_NEAR(reference_duration(path, l, 20000), 17.0, 17.0 * 1e-3);
}

TEST(ToppraOracle, DurationConvergesWithGridRefinement) {
  // The grid solution is feasible for the continuous problem only up to
  // O(ds^2); its duration converges as the grid is refined.
  const std::vector<Vec3> pts = {Vec3(0, 0, 2), Vec3(6, 4, 3), Vec3(10, -3, 5), Vec3(15, 2, 2), Vec3(22, 0, 4)};
  AxisLimits l;
  l.v_max_mps = Vec3(3, 2.5, 1);
  l.a_max_mps2 = Vec3(1.5, 1, 0.8);
  double prev = 0.0;
  for (int n : {250, 1000, 4000}) {
    ToppraOptions opt;
    opt.grid_intervals = n;
    Trajectory traj;
    ASSERT_TRUE(plan_time_optimal(pts, l, opt, &traj).ok());
    if (prev > 0.0) {
      EXPECT_NEAR(traj.duration_s(), prev, 5e-3 * prev) << n;
    }
    prev = traj.duration_s();
  }
}

}  // namespace
}  // namespace apfsim::planning
