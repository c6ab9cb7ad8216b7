// Moving obstacles in the ray casters: Embree (set_time) against the Bullet
// reference (BulletStaticGeometry::set_time) and the brute-force caster, ray
// for ray, at several times; and a closed-form moving-sphere range.
#include "brute_force_caster.hpp"
#include "sim/lidar/bullet_ray_caster.hpp"
#include "sim/lidar/embree_ray_caster.hpp"
#include "sim/lidar/scan_pattern.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

namespace apfsim::sim {
namespace {

using testing::box;
using testing::cylinder;
using testing::pose;
using testing::sphere;

ObstacleMotion velocity(const Vec3& v_W_mps, double start_time_s = 0.0) {
  ObstacleMotion m;
  m.kind = ObstacleMotion::Kind::kVelocity;
  m.velocity_W_mps = v_W_mps;
  m.start_time_s = start_time_s;
  return m;
}

ObstacleMotion path(std::vector<Vec3> points_W_m, double speed_mps, ObstacleMotion::Mode mode) {
  ObstacleMotion m;
  m.kind = ObstacleMotion::Kind::kPath;
  m.path_W_m = std::move(points_W_m);
  m.speed_mps = speed_mps;
  m.mode = mode;
  return m;
}

// A dozen static shapes (boxes, cylinders, spheres, the torus mesh) around
// the origin, then a moving box, sphere, cylinder (tilted) and torus mesh
// crossing the sensors' views; ground on.
WorldGeometry moving_world() {
  WorldGeometry w = testing::mixed_world(7, 12);
  Shape b = box(Vec3(2, 1, 3), pose(Vec3(6, 4, 1.5), 0.5));
  b.motion = velocity(Vec3(-1.5, -0.5, 0), 0.3);
  w.obstacles.push_back(b);
  Shape s = sphere(1.2, pose(Vec3(-6, 2, 2.5)));
  s.motion = path({Vec3(-2, 7, 2.5), Vec3(3, 7, 4)}, 2.0, ObstacleMotion::Mode::kLoop);
  w.obstacles.push_back(s);
  Shape c = cylinder(0.8, 4.0, pose(Vec3(2, -7, 2), 0.0, 0.3, 0.2));
  c.motion = path({Vec3(-5, -5, 2), Vec3(-5, -9, 2.5)}, 1.5, ObstacleMotion::Mode::kPingpong);
  w.obstacles.push_back(c);
  Shape t = testing::mesh(testing::make_torus(1.5, 0.5, 32, 10), pose(Vec3(8, -2, 2.5), 0.3, 1.2, 0.0));
  t.motion = path({Vec3(4, 2, 3), Vec3(4, 6, 2.5)}, 1.0, ObstacleMotion::Mode::kOnce);
  w.obstacles.push_back(t);
  return w;
}

struct Agreement {
  long rays = 0, agree = 0, hits = 0, same_object = 0;
  double max_err = 0.0;
  std::vector<long> hits_on;  // per obstacle, in caster `a`
};

// Ray for ray: same hit/miss, same object, |range difference| <= 1 cm.
Agreement compare(RayCaster& a, RayCaster& b, size_t obstacles) {
  const ScanPattern pattern{LidarConfig{}};
  const std::vector<std::pair<Vec3, Vec3>> poses = {
      {Vec3(0, 0, 2), Vec3(0, 0, 0)}, {Vec3(1, -1, 1.5), Vec3(0.7, 0.1, -0.05)}, {Vec3(-2, 3, 3), Vec3(-2, -0.2, 0.1)}};
  Agreement s;
  s.hits_on.assign(obstacles, 0);
  for (const auto& [p, ypr] : poses) {
    const Mat3 R = pose(p, ypr.x(), ypr.y(), ypr.z()).linear();
    RayHits ha, hb;
    a.cast(p, R, pattern.directions_S(), 100.0, &ha);
    b.cast(p, R, pattern.directions_S(), 100.0, &hb);
    for (size_t i = 0; i < ha.range_m.size(); ++i) {
      ++s.rays;
      if (ha.object[i] >= 0) ++s.hits_on[static_cast<size_t>(ha.object[i])];
      const bool ah = ha.object[i] != kNoHit, bh = hb.object[i] != kNoHit;
      if (ah != bh) continue;
      if (!ah) {
        ++s.agree;
        continue;
      }
      ++s.hits;
      const double err = std::abs(static_cast<double>(ha.range_m[i]) - hb.range_m[i]);
      if (ha.object[i] == hb.object[i]) ++s.same_object;
      if (err <= 0.01 && ha.object[i] == hb.object[i]) ++s.agree;
      s.max_err = std::max(s.max_err, err);
    }
  }
  return s;
}

TEST(MovingObstacleCasts, EmbreeAgreesWithBulletAndBruteForceRayForRayAtSeveralTimes) {
  const WorldGeometry g = moving_world();
  const size_t n = g.obstacles.size();
  ASSERT_TRUE(has_moving_obstacles(g));
  testing::BulletWorld bw(g);
  BulletRayCaster bullet(&bw.world);
  EmbreeRayCaster embree(g);
  testing::BruteForceCaster brute(g);
  for (double t : {0.0, 0.3, 1.7, 4.2, 9.05, 23.6}) {
    bw.statics.set_time(t);
    bullet.set_time(t);  // a no-op: the world's owner placed the objects
    embree.set_time(t);
    brute.set_time(t);
    for (auto mode : {EmbreeRayCaster::Mode::kSingle, EmbreeRayCaster::Mode::kStream,
                      EmbreeRayCaster::Mode::kPacket16}) {
      embree.set_mode(mode);
      const Agreement s = compare(embree, bullet, n);
      std::printf("t %.2f s mode %d: %ld rays, %ld hits, agreement %.4f %%, max range err %.3g m\n", t,
                  static_cast<int>(mode), s.rays, s.hits, 100.0 * static_cast<double>(s.agree) / s.rays, s.max_err);
      EXPECT_GE(static_cast<double>(s.agree) / static_cast<double>(s.rays), 0.999) << "t " << t;
      EXPECT_GE(static_cast<double>(s.same_object) / static_cast<double>(s.hits), 0.999) << "t " << t;
      // The moving obstacles are in view: the comparison covers them.
      for (size_t k = n - 4; k < n; ++k) EXPECT_GT(s.hits_on[k], 50) << "obstacle " << k << " t " << t;
    }
    const Agreement e = compare(embree, brute, n);
    EXPECT_GE(static_cast<double>(e.agree) / static_cast<double>(e.rays), 0.9999) << "t " << t;
    EXPECT_LT(e.max_err, 5e-3) << "t " << t;
  }
}

TEST(MovingObstacleCasts, EmbreeBackAtAnEarlierTimeGivesTheSameScanBitForBit) {
  const WorldGeometry g = moving_world();
  EmbreeRayCaster embree(g);
  const ScanPattern pattern{LidarConfig{}};
  RayHits h0, h1, h2;
  embree.cast(Vec3(0, 0, 2), Mat3::Identity(), pattern.directions_S(), 100.0, &h0);
  embree.set_time(3.0);
  embree.cast(Vec3(0, 0, 2), Mat3::Identity(), pattern.directions_S(), 100.0, &h1);
  embree.set_time(0.0);
  embree.cast(Vec3(0, 0, 2), Mat3::Identity(), pattern.directions_S(), 100.0, &h2);
  EXPECT_NE(h0.range_m, h1.range_m);  // the obstacles moved
  EXPECT_EQ(h0.range_m, h2.range_m);
  EXPECT_EQ(h0.object, h2.object);
}

// Seen from outside both scenes' bounds, packets leave out what cannot be
// hit, with the moving scene's bounds as set_time leaves them: at every
// time the hits are single-ray casting's, bit for bit.
TEST(MovingObstacleCasts, EmbreePacketsFromOutsideMatchSingleRaysAtEveryTime) {
  const WorldGeometry g = moving_world();
  const ScanPattern pattern{LidarConfig{}};
  EmbreeRayCaster single(g, EmbreeRayCaster::Mode::kSingle);
  EmbreeRayCaster packets(g, EmbreeRayCaster::Mode::kPacket16);
  packets.set_layout(pattern.channels());
  const Vec3 o(55, -20, 3);
  const Mat3 R = pose(o, 2.8, 0.05, -0.03).linear();
  long moving_hits = 0;
  for (double t : {0.0, 1.5, 4.0, 7.0, 12.0}) {
    single.set_time(t);
    packets.set_time(t);
    RayHits a, b;
    single.cast(o, R, pattern.directions_S(), 100.0, &a);
    packets.cast_scan(o, R, pattern, 100.0, &b);
    EXPECT_GT(packets.last_cast_skipped(), 100u) << "t = " << t;
    EXPECT_EQ(a.object, b.object) << "t = " << t;
    ASSERT_EQ(a.range_m.size(), b.range_m.size());
    EXPECT_EQ(std::memcmp(a.range_m.data(), b.range_m.data(), a.range_m.size() * sizeof(float)), 0) << "t = " << t;
    for (int obj : a.object) moving_hits += obj >= 12;  // the moving shapes follow the 12 static ones
  }
  EXPECT_GT(moving_hits, 50);
}

// Both scenes' packets at every vector level this CPU runs give the
// baseline's hits bit for bit, from inside and from outside, at every time.
TEST(MovingObstacleCasts, EmbreePacketsAtEveryVectorLevelGiveTheBaselineHitsAtEveryTime) {
  if (simd_supported() == SimdLevel::kBaseline) GTEST_SKIP() << "this CPU has no vector level beyond the baseline";
  const WorldGeometry g = moving_world();
  const ScanPattern pattern{LidarConfig{}};
  EmbreeRayCaster baseline(g, EmbreeRayCaster::Mode::kPacket16);
  EmbreeRayCaster vector(g, EmbreeRayCaster::Mode::kPacket16);
  baseline.set_simd(SimdLevel::kBaseline);
  baseline.set_layout(pattern.channels());
  vector.set_layout(pattern.channels());
  long moving_hits = 0;
  for (SimdLevel level : {SimdLevel::kAvx2, SimdLevel::kAvx512}) {
    if (vector.set_simd(level) != level) continue;
    for (double t : {0.0, 1.5, 4.0, 7.0, 12.0}) {
      baseline.set_time(t);
      vector.set_time(t);
      for (const Vec3& o : {Vec3(0, 0, 2), Vec3(55, -20, 3)}) {
        const Mat3 R = pose(o, 2.8, 0.05, -0.03).linear();
        RayHits a, b;
        baseline.cast_scan(o, R, pattern, 100.0, &a);
        vector.cast_scan(o, R, pattern, 100.0, &b);
        EXPECT_EQ(a.object, b.object) << simd_name(level) << ", t = " << t;
        ASSERT_EQ(a.range_m.size(), b.range_m.size());
        EXPECT_EQ(std::memcmp(a.range_m.data(), b.range_m.data(), a.range_m.size() * sizeof(float)), 0)
            << simd_name(level) << ", t = " << t;
        for (int obj : a.object) moving_hits += obj >= 12;
      }
    }
  }
  EXPECT_GT(moving_hits, 50);
}

TEST(MovingObstacleCasts, StaticWorldIgnoresSetTime) {
  const WorldGeometry g = testing::mixed_world(7, 12);
  ASSERT_FALSE(has_moving_obstacles(g));
  EmbreeRayCaster embree(g);
  const ScanPattern pattern{LidarConfig{}};
  RayHits h0, h1;
  embree.cast(Vec3(0, 0, 2), Mat3::Identity(), pattern.directions_S(), 100.0, &h0);
  embree.set_time(42.0);
  embree.cast(Vec3(0, 0, 2), Mat3::Identity(), pattern.directions_S(), 100.0, &h1);
  EXPECT_EQ(h0.range_m, h1.range_m);
  EXPECT_EQ(h0.object, h1.object);
}

// A sphere (radius 1) starting at (10, 0, 2), moving along +x at 2 m/s from
// t = 1 s, behind a static box off the ray; a ray from (0, 0, 2) along +x:
// range = x_centre(t) - 1.
TEST(MovingObstacleCasts, SphereMovingAlongTheRayGivesTheClosedFormRange) {
  WorldGeometry g;
  g.ground = true;
  g.obstacles.push_back(box(Vec3(1, 1, 1), pose(Vec3(5, 3, 2))));
  Shape s = sphere(1.0, pose(Vec3(10, 0, 2)));
  s.motion = velocity(Vec3(2, 0, 0), 1.0);
  g.obstacles.push_back(s);
  testing::BulletWorld bw(g);
  BulletRayCaster bullet(&bw.world);
  EmbreeRayCaster embree(g);
  const std::vector<Vec3> dirs = {Vec3(1, 0, 0)};
  for (double t : {0.0, 1.0, 2.5, 3.75, 20.0}) {
    const double expected_m = 10.0 + 2.0 * std::max(0.0, t - 1.0) - 1.0;
    bw.statics.set_time(t);
    embree.set_time(t);
    RayHits h;
    bullet.cast(Vec3(0, 0, 2), Mat3::Identity(), dirs, 100.0, &h);
    EXPECT_EQ(h.object[0], 1) << "bullet t " << t;
    EXPECT_NEAR(h.range_m[0], expected_m, 5e-3) << "bullet t " << t;
    for (auto mode : {EmbreeRayCaster::Mode::kSingle, EmbreeRayCaster::Mode::kStream,
                      EmbreeRayCaster::Mode::kPacket16}) {
      embree.set_mode(mode);
      embree.cast(Vec3(0, 0, 2), Mat3::Identity(), dirs, 100.0, &h);
      EXPECT_EQ(h.object[0], 1) << "embree t " << t;
      EXPECT_NEAR(h.range_m[0], expected_m, 2e-4) << "embree t " << t;
    }
  }
  // Past the range limit (t = 60: centre at x = 128): a miss.
  embree.set_time(60.0);
  RayHits h;
  embree.cast(Vec3(0, 0, 2), Mat3::Identity(), dirs, 100.0, &h);
  EXPECT_EQ(h.object[0], kNoHit);
}

// A moving box passes in front of a static wall: the nearer one is hit.
TEST(MovingObstacleCasts, MovingObstacleInFrontOfStaticOneOccludesItAndNotBehind) {
  WorldGeometry g;
  g.ground = false;
  g.obstacles.push_back(box(Vec3(1, 20, 20), pose(Vec3(10.5, 0, 0))));  // wall, face x = 10
  Shape b = box(Vec3(1, 1, 1), pose(Vec3(5, -10, 0)));
  b.motion = path({Vec3(5, 10, 0), Vec3(15, 10, 0), Vec3(15, -10, 0)}, 4.0, ObstacleMotion::Mode::kLoop);
  g.obstacles.push_back(b);
  EmbreeRayCaster embree(g);
  testing::BulletWorld bw(g);
  BulletRayCaster bullet(&bw.world);
  const std::vector<Vec3> dirs = {Vec3(1, 0, 0)};
  // t = 2.5: box at (5, 0, 0), face x = 4.5, in front. t = 10: at (15, 0, 0), behind the wall.
  for (const auto& [t, object, range] : {std::tuple{2.5, 1, 4.5}, std::tuple{10.0, 0, 10.0}}) {
    embree.set_time(t);
    bw.statics.set_time(t);
    for (RayCaster* c : {static_cast<RayCaster*>(&embree), static_cast<RayCaster*>(&bullet)}) {
      RayHits h;
      c->cast(Vec3::Zero(), Mat3::Identity(), dirs, 100.0, &h);
      EXPECT_EQ(h.object[0], object) << c->name() << " t " << t;
      EXPECT_NEAR(h.range_m[0], range, 5e-3) << c->name() << " t " << t;
    }
  }
}

}  // namespace
}  // namespace apfsim::sim
