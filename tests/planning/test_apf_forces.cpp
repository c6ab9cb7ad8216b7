// APF forces (paper Eqs. 3-7) against hand-computed literal values.
//
// Common numbers: k_rt = 153, k_rr = 1720, d0 = 15, vehicle at the origin
// heading phi = 0 (+x) unless stated. For d = 5:
//   scale = (1/5 - 1/15) / 5^3 = (2/15) / 125 = 2/1875
//   k_rt scale = 306/1875  = 0.1632
//   k_rr scale = 3440/1875 = 1.834666...
#include "planning/apf/apf_forces.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace apfsim::planning {
namespace {

constexpr double kTol = 1e-9;

PerceivedObstacle obstacle(const Vec3& nearest, const Vec3& centroid) {
  PerceivedObstacle o;
  o.nearest_W_m = nearest;
  o.centroid_W_m = centroid;
  o.min_W_m = nearest.cwiseMin(centroid);
  o.max_W_m = nearest.cwiseMax(centroid);
  o.points = 10;
  return o;
}
PerceivedObstacle obstacle(const Vec3& p) { return obstacle(p, p); }

void expect_vec(const Vec3& got, const Vec3& want, double tol, const char* what) {
  EXPECT_NEAR(got.x(), want.x(), tol) << what;
  EXPECT_NEAR(got.y(), want.y(), tol) << what;
  EXPECT_NEAR(got.z(), want.z(), tol) << what;
}

TEST(ApfForces, ObstacleStraightAheadTurnsLeft) {
  // Obstacle at (5,0,0): q - q_o = (-5,0,0).
  //   F_rt = 0.1632 * (-5,0,0) = (-0.816, 0, 0)            (pushes back)
  //   rho = atan2(0,5) = 0, theta = 0 >= 0 -> R = [[0,1],[-1,0]]
  //   R (r - r_o) = (0*-5 + 1*0, -1*-5 + 0*0) = (0, 5)
  //   F_rr = 1.834666.. * (0,5,0) = (0, 9.173333.., 0)     (pushes left, +y)
  const ApfForces f = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(5, 0, 0))}, ApfParams{});
  expect_vec(f.f_rt, Vec3(-0.816, 0, 0), kTol, "f_rt");
  expect_vec(f.f_rr, Vec3(0, 17200.0 / 1875.0, 0), kTol, "f_rr");
  expect_vec(f.f_t, Vec3(-0.816, 17200.0 / 1875.0, 0), kTol, "f_t");
}

TEST(ApfForces, TurnDirectionFollowsSignOfTheta) {
  // Same obstacle dead ahead, heading tilted by +-0.1 rad (F_rt unchanged).
  // phi = +0.1: theta = 0.1 >= 0 -> R = [[0,1],[-1,0]] -> (0,  5) -> +y, left.
  // phi = -0.1: theta = -0.1 < 0 -> R = [[0,-1],[1,0]] -> (0, -5) -> -y, right.
  const std::vector<PerceivedObstacle> obs = {obstacle(Vec3(5, 0, 0))};
  const ApfForces ccw = compute_repulsive_forces(Vec3::Zero(), 0.1, obs, ApfParams{});
  const ApfForces cw = compute_repulsive_forces(Vec3::Zero(), -0.1, obs, ApfParams{});
  expect_vec(ccw.f_rr, Vec3(0, 9.173333333333333, 0), 1e-9, "theta >= 0");
  expect_vec(cw.f_rr, Vec3(0, -9.173333333333333, 0), 1e-9, "theta < 0");
  expect_vec(ccw.f_rt, Vec3(-0.816, 0, 0), kTol, "f_rt +");
  expect_vec(cw.f_rt, Vec3(-0.816, 0, 0), kTol, "f_rt -");
}

TEST(ApfForces, ObstacleToTheLeftPushesRightAndForward) {
  // Obstacle at (3,4,0), d = 5: q - q_o = (-3,-4,0).
  //   F_rt = 0.1632 * (-3,-4,0) = (-0.4896, -0.6528, 0)
  //   rho = atan2(4,3) = 0.9273, theta = -0.9273 < 0 -> R = [[0,-1],[1,0]]
  //   R (-3,-4) = (0*-3 - 1*-4, 1*-3 + 0*-4) = (4, -3)
  //   F_rr = 1.834666.. * (4,-3,0) = (7.338666.., -5.504, 0)
  const ApfForces f = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(3, 4, 0))}, ApfParams{});
  expect_vec(f.f_rt, Vec3(-0.4896, -0.6528, 0), kTol, "f_rt");
  expect_vec(f.f_rr, Vec3(13760.0 / 1875.0, -5.504, 0), kTol, "f_rr");
}

TEST(ApfForces, ObstacleToTheRightPushesLeftAndForward) {
  // Obstacle at (3,-4,0): q - q_o = (-3,4,0).
  //   F_rt = (-0.4896, 0.6528, 0)
  //   theta = +0.9273 >= 0 -> R = [[0,1],[-1,0]], R (-3,4) = (4, 3)
  //   F_rr = (7.338666.., 5.504, 0)
  const ApfForces f = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(3, -4, 0))}, ApfParams{});
  expect_vec(f.f_rt, Vec3(-0.4896, 0.6528, 0), kTol, "f_rt");
  expect_vec(f.f_rr, Vec3(13760.0 / 1875.0, 5.504, 0), kTol, "f_rr");
}

TEST(ApfForces, ObstacleAboveHasRotationInXYOnly) {
  // Obstacle at (3,0,4), d = 5: F_rt = 0.1632 * (-3,0,-4) = (-0.4896, 0, -0.6528)
  // r - r_o = (-3, 0), theta = 0 -> R (-3,0) = (0, 3) -> F_rr = (0, 5.504, 0).
  const ApfForces f = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(3, 0, 4))}, ApfParams{});
  expect_vec(f.f_rt, Vec3(-0.4896, 0, -0.6528), kTol, "f_rt");
  expect_vec(f.f_rr, Vec3(0, 5.504, 0), kTol, "f_rr");
  EXPECT_EQ(f.f_rr.z(), 0.0);
}

TEST(ApfForces, VehicleOffOriginAndHeadingMinusX) {
  // Vehicle at (10,10,3) heading phi = pi (-x); obstacle at (5,10,3) dead
  // ahead: rho = atan2(0,-5) = pi, theta = wrap(0) = 0 -> R = [[0,1],[-1,0]].
  // q - q_o = (5,0,0): F_rt = (0.816, 0, 0);  R (5,0) = (0,-5): F_rr = (0,-9.1733,0),
  // i.e. the vehicle's left (heading -x, left is -y).
  const ApfForces f = compute_repulsive_forces(Vec3(10, 10, 3), kPi, {obstacle(Vec3(5, 10, 3))}, ApfParams{});
  expect_vec(f.f_rt, Vec3(0.816, 0, 0), kTol, "f_rt");
  expect_vec(f.f_rr, Vec3(0, -17200.0 / 1875.0, 0), kTol, "f_rr");
}

TEST(ApfForces, ThetaIsWrapped) {
  // Heading -pi + 0.01 (almost -x), obstacle dead ahead on -x: rho = pi,
  // phi - rho = -2 pi + 0.01, wrapped to +0.01 >= 0 -> left turn as above.
  // Without the wrap it would be < 0 and turn the other way.
  const ApfForces f = compute_repulsive_forces(Vec3::Zero(), -kPi + 0.01, {obstacle(Vec3(-5, 0, 0))}, ApfParams{});
  expect_vec(f.f_rr, Vec3(0, -17200.0 / 1875.0, 0), kTol, "f_rr");
}

TEST(ApfForces, BeyondD0IsZero) {
  const ApfForces f = compute_repulsive_forces(
      Vec3::Zero(), 0.0, {obstacle(Vec3(15.5, 0, 0)), obstacle(Vec3(10, 11.2, 0)), obstacle(Vec3(0, 0, -40))},
      ApfParams{});
  EXPECT_EQ(f.f_rt, Vec3::Zero());
  EXPECT_EQ(f.f_rr, Vec3::Zero());
  EXPECT_EQ(f.f_t, Vec3::Zero());
}

TEST(ApfForces, ExactlyAtD0HasZeroMagnitude) {
  // d = 15 exactly (|(9,12,0)| = 15): (1/15 - 1/15) = 0.
  for (const Vec3& p : {Vec3(15, 0, 0), Vec3(9, 12, 0), Vec3(0, 0, 15)}) {
    const ApfForces f = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(p)}, ApfParams{});
    EXPECT_EQ(f.f_t.norm(), 0.0);
  }
  // Just inside: tiny but non-zero.
  const ApfForces in = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(14.9, 0, 0))}, ApfParams{});
  EXPECT_GT(in.f_t.norm(), 0.0);
}

TEST(ApfForces, VeryCloseIsFiniteAndLarge) {
  // d = 0.01 < d_min = 0.05: d floored at 0.05 and the direction rescaled to
  // length 0.05: scale = (1/0.05 - 1/15) / 0.05^3 = 19.93333 / 1.25e-4 = 159466.67
  //   F_rt = 153 * 159466.67 * (-0.05, 0, 0) = (-1219920, 0, 0)
  //   F_rr = 1720 * 159466.67 * (0, 0.05, 0) = (0, 13714133.33, 0)
  const ApfForces f = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(0.01, 0, 0))}, ApfParams{});
  expect_vec(f.f_rt, Vec3(-1219920.0, 0, 0), 1e-6, "f_rt");
  expect_vec(f.f_rr, Vec3(0, 13714133.333333333, 0), 1e-5, "f_rr");
  // Exactly coincident with the nearest point (centroid ahead): same
  // magnitude, pushed backwards against the heading.
  const ApfForces c =
      compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3::Zero(), Vec3(1, 0, 0))}, ApfParams{});
  ASSERT_TRUE(c.f_t.allFinite());
  expect_vec(c.f_rt, Vec3(-1219920.0, 0, 0), 1e-6, "coincident f_rt");
  // Straight below the vehicle: no xy offset, F_rr = 0, still finite.
  const ApfForces b = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(0, 0, -2))}, ApfParams{});
  ASSERT_TRUE(b.f_t.allFinite());
  EXPECT_EQ(b.f_rr, Vec3::Zero());
  EXPECT_GT(b.f_rt.z(), 0.0);
}

TEST(ApfForces, SeveralObstaclesSum) {
  // Ahead (5,0,0) + left (3,4,0) + right (3,-4,0), values from the tests above:
  //   F_rt = (-0.816 - 0.4896 - 0.4896, 0 - 0.6528 + 0.6528, 0) = (-1.7952, 0, 0)
  //   F_rr = (0 + 7.338666 + 7.338666, 9.173333 - 5.504 + 5.504, 0)
  //        = (14.677333.., 9.173333.., 0)
  const ApfForces f = compute_repulsive_forces(
      Vec3::Zero(), 0.0,
      {obstacle(Vec3(5, 0, 0)), obstacle(Vec3(3, 4, 0)), obstacle(Vec3(3, -4, 0)), obstacle(Vec3(40, 0, 0))},
      ApfParams{});
  expect_vec(f.f_rt, Vec3(-1.7952, 0, 0), kTol, "f_rt");
  expect_vec(f.f_rr, Vec3(27520.0 / 1875.0, 17200.0 / 1875.0, 0), kTol, "f_rr");
  expect_vec(f.f_t, f.f_rt + f.f_rr, 1e-12, "f_t");
}

TEST(ApfForces, CentroidVersusNearestPoint) {
  // Nearest point at (5,0,0), centroid at (10,0,0).
  const std::vector<PerceivedObstacle> obs = {obstacle(Vec3(5, 0, 0), Vec3(10, 0, 0))};
  ApfParams p;
  expect_vec(compute_repulsive_forces(Vec3::Zero(), 0.0, obs, p).f_rt, Vec3(-0.816, 0, 0), kTol, "nearest");
  // Centroid: d = 10, scale = (1/10 - 1/15) / 1000 = 1/30000
  //   F_rt = 153/30000 * (-10,0,0) = (-0.051, 0, 0)
  //   F_rr = 1720/30000 * (0,10,0) = (0, 0.573333.., 0)
  p.obstacle_point = ApfParams::ObstaclePoint::kCentroid;
  const ApfForces f = compute_repulsive_forces(Vec3::Zero(), 0.0, obs, p);
  expect_vec(f.f_rt, Vec3(-0.051, 0, 0), kTol, "centroid f_rt");
  expect_vec(f.f_rr, Vec3(0, 0.57333333333333333, 0), kTol, "centroid f_rr");
}

TEST(ApfForces, ThetaUsesTheCentroidNotTheNearestPoint) {
  // Nearest point to the right (3,-4,0) but centroid to the left (3,4,0):
  // theta = 0 - atan2(4,3) < 0 -> R = [[0,-1],[1,0]] applied to the nearest
  // point offset (-3,4): (-4,-3) -> F_rr = 1.834666 * (-4,-3,0).
  const ApfForces f = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(3, -4, 0), Vec3(3, 4, 0))},
                                               ApfParams{});
  expect_vec(f.f_rr, Vec3(-13760.0 / 1875.0, -5.504, 0), kTol, "f_rr");
}

TEST(ApfForces, ZeroRotationalGainIsConventionalApf) {
  ApfParams p;
  p.k_rr = 0.0;
  const ApfForces f = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(3, 4, 0))}, p);
  EXPECT_EQ(f.f_rr, Vec3::Zero());
  expect_vec(f.f_t, Vec3(-0.4896, -0.6528, 0), kTol, "f_t");
}

TEST(ApfForces, ThresholdSwitch) {
  // d = 5 ahead: |f_t| = |(-0.816, 9.1733)| = 9.21 >= 0.2 -> active.
  // d = 14.9 ahead: scale * d = (0.1 / (14.9 * 15)) / 14.9^2 = 2.0153e-6,
  //   |f_t| = 2.0153e-6 * |(153, 1720)| = 3.48e-3 < 0.2 -> inactive.
  ApfParams p;
  const ApfForces near = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(5, 0, 0))}, p);
  const ApfForces far = compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(14.9, 0, 0))}, p);
  EXPECT_TRUE(apf_active(near, p));
  EXPECT_FALSE(apf_active(far, p));
  EXPECT_NEAR(far.f_t.norm(), 3.4801e-3, 1e-6);
  EXPECT_FALSE(apf_active(ApfForces{}, p));
}

TEST(ApfForces, NonFiniteInputGivesZeroNotNaN) {
  const ApfForces a =
      compute_repulsive_forces(Vec3::Zero(), 0.0, {obstacle(Vec3(std::nan(""), 1, 0)), obstacle(Vec3(5, 0, 0))},
                               ApfParams{});
  ASSERT_TRUE(a.f_t.allFinite());
  expect_vec(a.f_rt, Vec3(-0.816, 0, 0), kTol, "NaN obstacle ignored");
  const ApfForces b = compute_repulsive_forces(Vec3(std::nan(""), 0, 0), 0.0, {obstacle(Vec3(5, 0, 0))}, ApfParams{});
  EXPECT_EQ(b.f_t, Vec3::Zero());
  EXPECT_EQ(compute_repulsive_forces(Vec3::Zero(), 0.0, {}, ApfParams{}).f_t, Vec3::Zero());
}

TEST(AttractiveForce, QuadraticWithSaturation) {
  // k_att = 2, goal (3,4,0) from the origin: F = 2 (3,4,0) = (6,8,0), |F| = 10.
  expect_vec(attractive_force(Vec3::Zero(), Vec3(3, 4, 0), 2.0, 20.0), Vec3(6, 8, 0), 1e-12, "unsaturated");
  expect_vec(attractive_force(Vec3::Zero(), Vec3(3, 4, 0), 2.0, 5.0), Vec3(3, 4, 0), 1e-12, "saturated at 5 N");
  expect_vec(attractive_force(Vec3::Zero(), Vec3(3, 4, 0), 2.0, 0.0), Vec3(6, 8, 0), 1e-12, "no saturation");
  expect_vec(attractive_force(Vec3(1, 1, 1), Vec3(1, 1, 1), 2.0, 5.0), Vec3::Zero(), 0.0, "at goal");
  EXPECT_EQ(attractive_force(Vec3(std::nan(""), 0, 0), Vec3(1, 1, 1), 2.0, 5.0), Vec3::Zero());
}

}  // namespace
}  // namespace apfsim::planning
