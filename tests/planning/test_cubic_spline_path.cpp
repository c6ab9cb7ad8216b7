#include "planning/path/cubic_spline_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace apfsim::planning {
namespace {

std::vector<Vec3> zigzag() {
  return {Vec3(0, 0, 1), Vec3(5, 3, 2), Vec3(8, -2, 4), Vec3(14, 1, 3), Vec3(20, 6, 1)};
}

TEST(CubicSplinePath, TwoPointsIsUnitSpeedStraightLine) {
  const Vec3 a(1, 2, 3), b(4, -2, 3);  // |b - a| = 5
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit({a, b}, &path).ok());
  EXPECT_DOUBLE_EQ(path.length_m(), 5.0);
  const Vec3 dir = (b - a) / 5.0;
  for (double s : {0.0, 0.7, 2.5, 4.99, 5.0}) {
    EXPECT_NEAR((path.position(s) - (a + s * dir)).norm(), 0.0, 1e-12) << s;
    EXPECT_NEAR((path.d1(s) - dir).norm(), 0.0, 1e-12) << s;
    EXPECT_NEAR(path.d2(s).norm(), 0.0, 1e-12) << s;
  }
  EXPECT_NEAR(path.arc_length_m(), 5.0, 1e-9);
  // Clamping outside [0, L].
  EXPECT_EQ(path.position(-3.0), a);
  EXPECT_EQ(path.position(99.0), b);
}

TEST(CubicSplinePath, PassesThroughEveryWaypointExactlyAtTheKnots) {
  const auto pts = zigzag();
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit(pts, &path).ok());
  ASSERT_EQ(path.knots_m().size(), pts.size());
  double chord = 0.0;
  for (size_t k = 0; k < pts.size(); ++k) {
    if (k > 0) chord += (pts[k] - pts[k - 1]).norm();
    EXPECT_NEAR(path.knots_m()[k], chord, 1e-12);
    EXPECT_NEAR((path.position(path.knots_m()[k]) - pts[k]).norm(), 0.0, 1e-12) << k;
  }
  EXPECT_EQ(path.position(0.0), pts.front());
  EXPECT_EQ(path.position(path.length_m()), pts.back());
}

TEST(CubicSplinePath, IsC2AtInteriorKnots) {
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit(zigzag(), &path).ok());
  const double eps = 1e-8;
  for (size_t k = 1; k + 1 < path.knots_m().size(); ++k) {
    const double s = path.knots_m()[k];
    // Left of the knot the previous segment's polynomial is used, right of
    // it the next one's: any jump would be O(1), smooth change is O(eps).
    EXPECT_NEAR((path.position(s - eps) - path.position(s + eps)).norm(), 0.0, 1e-6) << k;
    EXPECT_NEAR((path.d1(s - eps) - path.d1(s + eps)).norm(), 0.0, 1e-6) << k;
    EXPECT_NEAR((path.d2(s - eps) - path.d2(s + eps)).norm(), 0.0, 1e-6) << k;
    // The third derivative does jump (a cubic spline is not C3).
    EXPECT_GT((path.d3(s - eps) - path.d3(s + eps)).norm(), 1e-3) << k;
  }
}

TEST(CubicSplinePath, NaturalEndConditions) {
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit(zigzag(), &path).ok());
  EXPECT_NEAR(path.d2(0.0).norm(), 0.0, 1e-12);
  EXPECT_NEAR(path.d2(path.length_m()).norm(), 0.0, 1e-12);
  EXPECT_GT(path.d2(path.knots_m()[1]).norm(), 1e-3);  // but not zero inside
}

TEST(CubicSplinePath, ThreePointSymmetricHandComputed) {
  // Points (0,0,0), (1,1,0), (2,0,0): h = sqrt(2) for both segments.
  // Natural spline, one interior equation:
  //   h M0 + 2 (2h) M1 + h M2 = 6 [ (y2 - y1)/h - (y1 - y0)/h ],  M0 = M2 = 0
  //   4 h M1 = 6 (0, -2, 0) / h  ->  M1 = (0, -12, 0) / (4 h^2) = (0, -1.5, 0).
  // Slope at the middle knot by symmetry: (1, 0, 0) / sqrt(2) * ... exactly
  //   q'(h) = (y1 - y0)/h + h (M0 + 2 M1)/6 = (1,1,0)/sqrt2 + sqrt2 (0,-3,0)/6
  //         = (0.70710678, 0.70710678 - 0.70710678, 0) = (1/sqrt2, 0, 0).
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit({Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)}, &path).ok());
  const double h = std::sqrt(2.0);
  EXPECT_NEAR((path.d2(h) - Vec3(0, -1.5, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((path.d1(h) - Vec3(1.0 / std::sqrt(2.0), 0, 0)).norm(), 0.0, 1e-12);
  // q'(0) = (y1 - y0)/h - h (2 M0 + M1)/6 = (1,1,0)/sqrt2 + sqrt2 (0,1.5,0)/6
  //       = (0.70710678, 0.70710678 + 0.35355339, 0).
  EXPECT_NEAR((path.d1(0.0) - Vec3(0.7071067811865476, 1.0606601717798214, 0)).norm(), 0.0, 1e-12);
}

TEST(CubicSplinePath, DropsConsecutiveDuplicates) {
  const Vec3 a(0, 0, 0), b(3, 4, 0), c(3, 4, 12);
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit({a, a, b, b, b, c, c}, &path).ok());
  ASSERT_EQ(path.points_m().size(), 3u);
  EXPECT_EQ(path.num_segments(), 2);
  EXPECT_DOUBLE_EQ(path.length_m(), 17.0);
  EXPECT_TRUE(path.d1(0.0).allFinite());
  EXPECT_NEAR((path.position(5.0) - b).norm(), 0.0, 1e-12);
}

TEST(CubicSplinePath, SingleDistinctPointIsZeroLength) {
  const Vec3 a(2, -1, 5);
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit({a, a, a}, &path).ok());
  EXPECT_EQ(path.length_m(), 0.0);
  EXPECT_EQ(path.num_segments(), 0);
  EXPECT_EQ(path.position(1.0), a);
  EXPECT_EQ(path.d1(0.0), Vec3::Zero());
  EXPECT_EQ(path.d2(0.0), Vec3::Zero());
  EXPECT_DOUBLE_EQ(path.distance_to_path_m(a + Vec3(0, 3, 4)), 5.0);
  CubicSplinePath one;
  ASSERT_TRUE(CubicSplinePath::fit({a}, &one).ok());
  EXPECT_EQ(one.length_m(), 0.0);
}

TEST(CubicSplinePath, RejectsBadInput) {
  CubicSplinePath path;
  Status st = CubicSplinePath::fit({}, &path);
  EXPECT_FALSE(st.ok());
  EXPECT_FALSE(st.message.empty());
  st = CubicSplinePath::fit({Vec3(0, 0, 0), Vec3(1, std::nan(""), 0)}, &path);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("not finite"), std::string::npos);
  st = CubicSplinePath::fit({Vec3(0, 0, 0), Vec3(std::numeric_limits<double>::infinity(), 0, 0)}, &path);
  EXPECT_FALSE(st.ok());
  EXPECT_FALSE(CubicSplinePath::fit({Vec3(0, 0, 0)}, nullptr).ok());
}

TEST(CubicSplinePath, DistanceToStraightLine) {
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit({Vec3(0, 0, 0), Vec3(10, 0, 0)}, &path).ok());
  double s = -1;
  EXPECT_NEAR(path.distance_to_path_m(Vec3(3.3, 3, 4), &s), 5.0, 1e-12);
  EXPECT_NEAR(s, 3.3, 1e-9);
  EXPECT_NEAR(path.distance_to_path_m(Vec3(13, 4, 0)), 5.0, 1e-12);   // beyond the end
  EXPECT_NEAR(path.distance_to_path_m(Vec3(-3, 0, -4)), 5.0, 1e-12);  // before the start
  EXPECT_NEAR(path.distance_to_path_m(Vec3(7, 0, 0)), 0.0, 1e-12);
}

// Skipping the segments whose control-point box is farther than a sample
// already seen leaves the distance and the nearest s as the full search
// gives them, bit for bit: random paths of 2 to 30 waypoints (tight turns,
// doubling back, long legs) and points near, on and far from them.
TEST(CubicSplinePath, SkippingFarSegmentsGivesTheFullSearchBitForBit) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int skipped_some = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int points = 2 + trial % 29;
    const double scale = trial % 3 == 0 ? 2.0 : 40.0;
    std::vector<Vec3> wp{Vec3(scale * U(rng), scale * U(rng), 2.0 + U(rng))};
    for (int i = 1; i < points; ++i) wp.push_back(wp.back() + Vec3(scale * U(rng), scale * U(rng), U(rng)));
    CubicSplinePath path;
    ASSERT_TRUE(CubicSplinePath::fit(wp, &path).ok());
    for (int q = 0; q < 40; ++q) {
      Vec3 p = path.position(path.length_m() * 0.5 * (1.0 + U(rng)));
      p += (q % 4 == 0 ? 0.0 : q % 4 == 1 ? 0.5 : q % 4 == 2 ? 5.0 : 200.0) * Vec3(U(rng), U(rng), U(rng));
      double s_full = -1.0, s_skip = -2.0;
      const double full = path.distance_to_path_m(p, &s_full, false);
      const double skip = path.distance_to_path_m(p, &s_skip, true);
      ASSERT_EQ(std::memcmp(&full, &skip, sizeof(double)), 0) << trial << " " << q;
      ASSERT_EQ(std::memcmp(&s_full, &s_skip, sizeof(double)), 0) << trial << " " << q;
      ASSERT_EQ(path.distance_to_path_m(p), skip);
    }
    skipped_some += path.num_segments() > 2;
  }
  EXPECT_GT(skipped_some, 30);
}

TEST(CubicSplinePath, DistanceMatchesBruteForceOnCurvedPath) {
  CubicSplinePath path;
  ASSERT_TRUE(CubicSplinePath::fit(zigzag(), &path).ok());
  // Brute force: 400k samples along the curve.
  const int n = 400000;
  std::vector<Vec3> dense(n + 1);
  for (int i = 0; i <= n; ++i) dense[static_cast<size_t>(i)] = path.position(path.length_m() * i / n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-5, 25), uy(-8, 10), uz(-3, 8);
  for (int trial = 0; trial < 25; ++trial) {
    const Vec3 p(ux(rng), uy(rng), uz(rng));
    double brute = std::numeric_limits<double>::infinity();
    for (const Vec3& q : dense) brute = std::min(brute, (q - p).norm());
    const double d = path.distance_to_path_m(p);
    EXPECT_LE(d, brute + 1e-12) << trial;
    EXPECT_NEAR(d, brute, 1e-6) << trial;  // sample spacing ~1e-4 m -> brute error ~1e-8
  }
  // On the curve itself.
  EXPECT_NEAR(path.distance_to_path_m(path.position(12.345)), 0.0, 1e-9);
}

}  // namespace
}  // namespace apfsim::planning
