// Bullet (reference), Embree and a brute-force closed-form caster on full
// VLP-16 scans of a mixed world (boxes, cylinders, spheres, rotated shapes,
// a torus mesh, ground) from several tilted poses.
#include "brute_force_caster.hpp"
#include "sim/lidar/bullet_ray_caster.hpp"
#include "sim/lidar/embree_ray_caster.hpp"
#include "sim/lidar/scan_pattern.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <algorithm>
#include <cstring>

namespace apfsim::sim {
namespace {

struct Pose {
  Vec3 p;
  double yaw, pitch, roll;
};

const std::vector<Pose>& poses() {
  static const std::vector<Pose> p = {
      {Vec3(0, 0, 2), 0.0, 0.0, 0.0},       {Vec3(3, -2, 1.2), 0.7, 0.1, -0.05},
      {Vec3(-5, 6, 4), -2.0, -0.2, 0.15},   {Vec3(12, 8, 0.8), 2.5, 0.3, 0.3},
      {Vec3(-20, -15, 6), 1.0, 0.0, -0.25}, {Vec3(7, -5, 3), 0.2, 0.4, 0.0},  // next to the torus
  };
  return p;
}

struct Agreement {
  long rays = 0, agree = 0, hits = 0, same_object = 0;
  double max_err = 0.0;
  double fraction() const { return static_cast<double>(agree) / static_cast<double>(rays); }
};

// Same hit/miss and |range difference| <= 1 cm counts as agreement.
Agreement compare(RayCaster& a, RayCaster& b) {
  const ScanPattern pattern{LidarConfig{}};
  Agreement s;
  for (const Pose& ps : poses()) {
    const Mat3 R = testing::pose(ps.p, ps.yaw, ps.pitch, ps.roll).linear();
    RayHits ha, hb;
    a.cast(ps.p, R, pattern.directions_S(), 100.0, &ha);
    b.cast(ps.p, R, pattern.directions_S(), 100.0, &hb);
    for (size_t i = 0; i < ha.range_m.size(); ++i) {
      ++s.rays;
      const bool ah = ha.object[i] != kNoHit, bh = hb.object[i] != kNoHit;
      if (ah != bh) continue;
      if (!ah) {
        ++s.agree;
        continue;
      }
      ++s.hits;
      const double err = std::abs(static_cast<double>(ha.range_m[i]) - hb.range_m[i]);
      if (err <= 0.01) ++s.agree;
      if (ha.object[i] == hb.object[i]) ++s.same_object;
      s.max_err = std::max(s.max_err, err);
    }
  }
  std::printf("%s vs %s: %ld rays, %ld hits, agreement %.4f %%, same object %.4f %% of hits, max range err %.3g m\n",
              a.name(), b.name(), s.rays, s.hits, 100.0 * s.fraction(),
              100.0 * static_cast<double>(s.same_object) / static_cast<double>(s.hits), s.max_err);
  return s;
}

TEST(BackendAgreement, EmbreeMatchesBulletOnMixedWorldScans) {
  const WorldGeometry g = testing::mixed_world(7);
  testing::BulletWorld bw(g);
  BulletRayCaster bullet(&bw.world);
  EmbreeRayCaster embree(g);
  for (auto mode : {EmbreeRayCaster::Mode::kSingle, EmbreeRayCaster::Mode::kStream,
                    EmbreeRayCaster::Mode::kPacket16}) {
    embree.set_mode(mode);
    const Agreement s = compare(bullet, embree);
    EXPECT_GE(s.fraction(), 0.999) << "mode " << static_cast<int>(mode);
    EXPECT_GT(s.hits, s.rays / 4);
  }
}

TEST(BackendAgreement, BothMatchABruteForceClosedFormCaster) {
  const WorldGeometry g = testing::mixed_world(7);
  testing::BulletWorld bw(g);
  BulletRayCaster bullet(&bw.world);
  EmbreeRayCaster embree(g);
  testing::BruteForceCaster brute(g);
  const Agreement e = compare(embree, brute);
  const Agreement b = compare(bullet, brute);
  EXPECT_GE(e.fraction(), 0.9999);
  EXPECT_LT(e.max_err, 5e-3);  // exact up to float rounding
  EXPECT_GE(b.fraction(), 0.9999);
}

// The packets of set_layout (one channel over 16 consecutive columns; the
// scan's 1800 columns end in a half-full block of 8) change only how rays
// are grouped: every hit is the one single-ray casting finds, bit for bit.
TEST(BackendAgreement, EmbreeChannelPacketsGiveTheSingleRayHitsBitForBit) {
  const ScanPattern pattern{LidarConfig{}};
  ASSERT_EQ(pattern.rays() % 16, 0);
  for (const WorldGeometry& g : {testing::mixed_world(7), testing::mixed_world(11, 32)}) {
    EmbreeRayCaster single(g, EmbreeRayCaster::Mode::kSingle);
    EmbreeRayCaster channels(g, EmbreeRayCaster::Mode::kPacket16);
    channels.set_layout(pattern.channels());
    EmbreeRayCaster columns(g, EmbreeRayCaster::Mode::kPacket16);  // no layout: 16 consecutive rays
    for (const Pose& ps : poses()) {
      const Mat3 R = testing::pose(ps.p, ps.yaw, ps.pitch, ps.roll).linear();
      RayHits a, b, c, d;
      single.cast(ps.p, R, pattern.directions_S(), 100.0, &a);
      channels.cast(ps.p, R, pattern.directions_S(), 100.0, &b);
      columns.cast(ps.p, R, pattern.directions_S(), 100.0, &c);
      channels.cast_scan(ps.p, R, pattern, 100.0, &d);  // the pattern's blocked directions
      ASSERT_EQ(a.range_m.size(), b.range_m.size());
      ASSERT_EQ(a.range_m.size(), d.range_m.size());
      for (size_t i = 0; i < a.range_m.size(); ++i) {
        ASSERT_EQ(a.object[i], b.object[i]) << "ray " << i;
        ASSERT_EQ(a.object[i], d.object[i]) << "ray " << i;
        ASSERT_EQ(std::memcmp(&a.range_m[i], &b.range_m[i], sizeof(float)), 0) << "ray " << i;
        ASSERT_EQ(std::memcmp(&a.range_m[i], &c.range_m[i], sizeof(float)), 0) << "ray " << i;
        ASSERT_EQ(std::memcmp(&a.range_m[i], &d.range_m[i], sizeof(float)), 0) << "ray " << i;
      }
    }
    // Directions that are not whole columns fall back to consecutive packets.
    std::vector<Vec3> odd(pattern.directions_S().begin(), pattern.directions_S().begin() + 16 * 7 + 5);
    RayHits a, b;
    single.cast(Vec3(0, 0, 2), Mat3::Identity(), odd, 100.0, &a);
    channels.cast(Vec3(0, 0, 2), Mat3::Identity(), odd, 100.0, &b);
    EXPECT_EQ(a.object, b.object);
    EXPECT_EQ(std::memcmp(a.range_m.data(), b.range_m.data(), a.range_m.size() * sizeof(float)), 0);
  }
}

// From outside a world's bounds most packets cannot reach it and are not
// cast (the S1 wall; the mixed world from 60-80 m and from above); every
// hit is still the one single-ray casting finds, bit for bit. From inside,
// nothing is left out.
TEST(BackendAgreement, EmbreePacketsFromOutsideTheWorldSkipOnlyWhatCannotBeHit) {
  const ScanPattern pattern{LidarConfig{}};
  WorldGeometry wall;
  wall.ground = true;
  wall.obstacles.push_back(testing::box(Vec3(1, 20, 8), testing::pose(Vec3(20, 0, 4))));
  const std::vector<std::pair<WorldGeometry, std::vector<Pose>>> cases = {
      {wall, {{Vec3(0, 0, 2), 0.0, 0.0, 0.0}, {Vec3(12, 9, 2.5), 0.4, 0.1, -0.1}, {Vec3(18.9, 0, 1), 3.0, 0.0, 0.0}}},
      {testing::mixed_world(7),
       {{Vec3(80, 5, 3), 3.1, 0.05, 0.0}, {Vec3(-10, -62, 9), 1.6, -0.1, 0.2}, {Vec3(2, 3, 40), 0.3, 1.3, 0.1}}},
  };
  for (const auto& [g, outside] : cases) {
    EmbreeRayCaster single(g, EmbreeRayCaster::Mode::kSingle);
    EmbreeRayCaster packets(g, EmbreeRayCaster::Mode::kPacket16);
    packets.set_layout(pattern.channels());
    for (const Pose& ps : outside) {
      const Mat3 R = testing::pose(ps.p, ps.yaw, ps.pitch, ps.roll).linear();
      RayHits a, b;
      single.cast(ps.p, R, pattern.directions_S(), 100.0, &a);
      packets.cast_scan(ps.p, R, pattern, 100.0, &b);
      EXPECT_GT(packets.last_cast_skipped(), 100u) << ps.p.transpose();
      EXPECT_EQ(a.object, b.object);
      ASSERT_EQ(a.range_m.size(), b.range_m.size());
      EXPECT_EQ(std::memcmp(a.range_m.data(), b.range_m.data(), a.range_m.size() * sizeof(float)), 0);
      EXPECT_GT(std::count_if(a.object.begin(), a.object.end(), [](int o) { return o >= 0; }), 100);
    }
    RayHits inside;
    packets.cast_scan(Vec3(10, 0.5, 2), Mat3::Identity(), pattern, 100.0, &inside);
    if (&g == &cases[1].first) {
      EXPECT_EQ(packets.last_cast_skipped(), 0u);
    }
  }
}

// The packet mode's own arithmetic (each packet's rays, the ground cut, the
// lanes' hits) is built for every vector level (core/simd.hpp): at each
// level this CPU runs, every scan is the baseline's bit for bit, from
// inside the worlds and from outside (the culled packets), by whole blocks
// and by consecutive rays. Without -ffp-contract=off, AVX-512F fuses the
// ground point's multiply and add and this fails.
TEST(BackendAgreement, EmbreePacketsAtEveryVectorLevelGiveTheBaselineHitsBitForBit) {
  if (simd_supported() == SimdLevel::kBaseline) GTEST_SKIP() << "this CPU has no vector level beyond the baseline";
  const ScanPattern pattern{LidarConfig{}};
  std::vector<Pose> views = poses();
  views.push_back({Vec3(80, 5, 3), 3.1, 0.05, 0.0});
  views.push_back({Vec3(2, 3, 40), 0.3, 1.3, 0.1});
  const std::vector<Vec3> odd(pattern.directions_S().begin(), pattern.directions_S().begin() + 16 * 40 + 9);
  for (const WorldGeometry& g : {testing::mixed_world(7), testing::mixed_world(11, 32)}) {
    EmbreeRayCaster baseline(g, EmbreeRayCaster::Mode::kPacket16);
    EmbreeRayCaster vector(g, EmbreeRayCaster::Mode::kPacket16);
    ASSERT_EQ(baseline.set_simd(SimdLevel::kBaseline), SimdLevel::kBaseline);
    baseline.set_layout(pattern.channels());
    vector.set_layout(pattern.channels());
    for (SimdLevel level : {SimdLevel::kAvx2, SimdLevel::kAvx512}) {
      if (vector.set_simd(level) != level) continue;  // the CPU lacks it
      long ground = 0;
      for (const Pose& ps : views) {
        const Mat3 R = testing::pose(ps.p, ps.yaw, ps.pitch, ps.roll).linear();
        RayHits a, b, c, d;
        baseline.cast_scan(ps.p, R, pattern, 100.0, &a);
        vector.cast_scan(ps.p, R, pattern, 100.0, &b);
        EXPECT_EQ(baseline.last_cast_skipped(), vector.last_cast_skipped());
        baseline.cast(ps.p, R, odd, 100.0, &c);
        vector.cast(ps.p, R, odd, 100.0, &d);
        EXPECT_EQ(a.object, b.object) << simd_name(level) << " at " << ps.p.transpose();
        EXPECT_EQ(c.object, d.object) << simd_name(level) << " at " << ps.p.transpose();
        ASSERT_EQ(a.range_m.size(), b.range_m.size());
        ASSERT_EQ(c.range_m.size(), d.range_m.size());
        EXPECT_EQ(std::memcmp(a.range_m.data(), b.range_m.data(), a.range_m.size() * sizeof(float)), 0)
            << simd_name(level) << " at " << ps.p.transpose();
        EXPECT_EQ(std::memcmp(c.range_m.data(), d.range_m.data(), c.range_m.size() * sizeof(float)), 0)
            << simd_name(level) << " at " << ps.p.transpose();
        ground += std::count(a.object.begin(), a.object.end(), kHitGround);
      }
      EXPECT_GT(ground, 10000);
    }
  }
}

TEST(BackendAgreement, BulletsOwnConvexCastIsOnlyApproximate) {
  // Documents why BulletRayCaster defaults to the closed-form narrowphase:
  // Bullet's iterative convex cast on the margin-0 primitives and the 1 km
  // ground box of BulletStaticGeometry misses the 1 cm / 99.9 % criterion.
  const WorldGeometry g = testing::mixed_world(7);
  testing::BulletWorld bw(g);
  BulletRayCaster::Options o;
  o.narrowphase = BulletRayCaster::Narrowphase::kBullet;
  BulletRayCaster bullet_own(&bw.world, o);
  testing::BruteForceCaster brute(g);
  const Agreement s = compare(bullet_own, brute);
  EXPECT_LT(s.fraction(), 0.999);
  EXPECT_GT(static_cast<double>(s.same_object) / static_cast<double>(s.hits), 0.95);
}

}  // namespace
}  // namespace apfsim::sim
