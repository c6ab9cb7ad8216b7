#include "sim/clearance.hpp"

#include "../lidar/test_worlds.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

using namespace apfsim;

namespace {
Shape box(const Vec3& size, const Vec3& xyz, double yaw = 0) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.box_size_m = size;
  s.X_WS = Eigen::Translation3d(xyz) * Eigen::AngleAxisd(yaw, Vec3::UnitZ());
  return s;
}
}  // namespace

TEST(Clearance, BoxFaceEdgeCornerAndInside) {
  const Shape b = box(Vec3(2, 4, 6), Vec3(10, 0, 3));
  EXPECT_NEAR(sim::distance_to_shape_m(b, Vec3(0, 0, 3)), 9.0, 1e-12);          // face
  EXPECT_NEAR(sim::distance_to_shape_m(b, Vec3(14, 5, 3)), std::hypot(3, 3), 1e-12);  // edge
  EXPECT_NEAR(sim::distance_to_shape_m(b, Vec3(12, 3, 7)), std::sqrt(3.0), 1e-12);    // corner
  EXPECT_NEAR(sim::distance_to_shape_m(b, Vec3(10, 0, 3)), -1.0, 1e-12);        // centre: inside by 1 m
}

TEST(Clearance, RotatedBox) {
  const Shape b = box(Vec3(2, 2, 2), Vec3(0, 0, 0), kPi / 4);
  // Along x the rotated square's corner is at sqrt(2).
  EXPECT_NEAR(sim::distance_to_shape_m(b, Vec3(3, 0, 0)), 3 - std::sqrt(2.0), 1e-12);
}

TEST(Clearance, CylinderAndSphere) {
  Shape c;
  c.kind = Shape::Kind::kCylinder;
  c.radius_m = 0.5;
  c.height_m = 6;
  c.X_WS = Eigen::Isometry3d(Eigen::Translation3d(5, 3, 3));
  EXPECT_NEAR(sim::distance_to_shape_m(c, Vec3(5, 0, 3)), 2.5, 1e-12);
  EXPECT_NEAR(sim::distance_to_shape_m(c, Vec3(5, 3, 10)), 4.0, 1e-12);  // top cap at z = 6
  EXPECT_NEAR(sim::distance_to_shape_m(c, Vec3(5, 4.5, 8)), std::hypot(1.0, 2.0), 1e-12);
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.radius_m = 1;
  s.X_WS = Eigen::Isometry3d(Eigen::Translation3d(8, -2, 2));
  EXPECT_NEAR(sim::distance_to_shape_m(s, Vec3(8, 2, 2)), 3.0, 1e-12);
}

TEST(Clearance, MeshMatchesTheBoxItTessellates) {
  // A closed unit cube as a mesh, checked against the analytic box.
  Shape m;
  m.kind = Shape::Kind::kMesh;
  for (int i = 0; i < 8; ++i) m.mesh.vertices_m.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& f : q) {
    m.mesh.triangles.emplace_back(f[0], f[1], f[2]);
    m.mesh.triangles.emplace_back(f[0], f[2], f[3]);
  }
  const Shape b = box(Vec3(1, 1, 1), Vec3::Zero());
  for (const Vec3& p : {Vec3(2, 0, 0), Vec3(1, 1, 1), Vec3(0.2, -3, 0.4), Vec3(0.1, 0.2, 0.1)}) {
    EXPECT_NEAR(sim::distance_to_shape_m(m, p), sim::distance_to_shape_m(b, p), 1e-6) << p.transpose();
  }
}

TEST(Clearance, NoObstaclesIsInfinite) {
  WorldGeometry w;
  int idx = 7;
  EXPECT_TRUE(std::isinf(sim::distance_to_obstacles_m(w, Vec3::Zero(), &idx)));
  EXPECT_EQ(idx, -1);
}

TEST(Clearance, MovingObstaclesAreMeasuredAtTheirPoseAtTheGivenTime) {
  WorldGeometry w;
  w.obstacles.push_back(box(Vec3(2, 2, 2), Vec3(0, 12, 1)));  // static: face y = 11, 11 m away
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.radius_m = 1;
  s.X_WS = Eigen::Isometry3d(Eigen::Translation3d(10, 0, 1));
  s.motion.kind = ObstacleMotion::Kind::kVelocity;
  s.motion.velocity_W_mps = Vec3(-2, 0, 0);
  s.motion.start_time_s = 1.0;
  w.obstacles.push_back(s);
  const Vec3 p(0, 0, 1);
  int idx = -5;
  // t = 0 (either overload) and before start_time: the sphere at x = 10.
  EXPECT_NEAR(sim::distance_to_obstacles_m(w, p, &idx), 9.0, 1e-12);
  EXPECT_EQ(idx, 1);
  EXPECT_NEAR(sim::distance_to_obstacles_m(w, p, 0.5, &idx), 9.0, 1e-12);
  // t = 3: centre at x = 10 - 2 * 2 = 6, surface 5 m away.
  EXPECT_NEAR(sim::distance_to_obstacles_m(w, p, 3.0, &idx), 5.0, 1e-12);
  EXPECT_EQ(idx, 1);
  EXPECT_NEAR(sim::distance_to_shape_m(s, p, 3.0), 5.0, 1e-12);
  // t = 6: centre at x = 0: the point is 1 m inside it.
  EXPECT_NEAR(sim::distance_to_obstacles_m(w, p, 6.0), -1.0, 1e-12);
  EXPECT_NEAR(sim::distance_to_obstacles_m(w, p, 6.0, &idx), -1.0, 1e-12);
  EXPECT_EQ(idx, 1);
  // Static shapes: the time changes nothing, bit for bit.
  EXPECT_EQ(sim::distance_to_shape_m(w.obstacles[0], Vec3(3, -2, 5), 123.0),
            sim::distance_to_shape_m(w.obstacles[0], Vec3(3, -2, 5)));
}

// The run loop's ClearanceIndex against the plain minimum it prunes: the same
// value and index, bit for bit, along seeded random walks (the previous
// nearest shape first) and jumps, in mixed worlds (boxes, cylinders, spheres,
// rotated shapes, a torus mesh) and with moving obstacles.
TEST(Clearance, SeededSweepTheIndexGivesThePlainMinimumBitForBit) {
  std::vector<WorldGeometry> worlds = {apfsim::testing::mixed_world(7), apfsim::testing::mixed_world(11, 32), apfsim::testing::mixed_world(3, 4)};
  WorldGeometry moving = apfsim::testing::mixed_world(5, 12);
  for (size_t i = 0; i < moving.obstacles.size(); i += 3) {
    moving.obstacles[i].motion.kind = ObstacleMotion::Kind::kVelocity;
    moving.obstacles[i].motion.velocity_W_mps = Vec3(1.0, -0.5, 0.0);
  }
  worlds.push_back(moving);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  long computed = 0;
  for (const WorldGeometry& w : worlds) {
    sim::ClearanceIndex index(w);
    Vec3 p(0, 0, 2);
    for (int k = 0; k < 3000; ++k) {
      p = k % 500 == 0 ? Vec3(30 * U(rng), 30 * U(rng), 4 + 3 * U(rng)) : Vec3(p + 0.3 * Vec3(U(rng), U(rng), U(rng)));
      const double t = 0.01 * k;
      int a = -5, b = -5;
      const double da = sim::distance_to_obstacles_m(w, p, t, &a);
      const double db = index.distance_m(p, t, &b);
      ASSERT_EQ(da, db) << "query " << k << " at " << p.transpose();
      ASSERT_EQ(a, b) << "query " << k;
      ++computed;
    }
  }
  EXPECT_EQ(computed, 12000);
  const WorldGeometry empty;  // the index keeps a pointer: the world must outlive it
  sim::ClearanceIndex none(empty);
  int i = 3;
  EXPECT_EQ(none.distance_m(Vec3(1, 2, 3), 0.0, &i), std::numeric_limits<double>::infinity());
  EXPECT_EQ(i, -1);
}
