#include "sim/lidar/bullet_ray_caster.hpp"
#include "sim/lidar/embree_ray_caster.hpp"
#include "sim/lidar/embree_rays.hpp"
#include "sim/lidar/lidar.hpp"
#include "test_worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>

namespace apfsim::sim {
namespace {

using testing::box;
using testing::pose;

enum class Backend { kBullet, kEmbree };

class LidarTest : public ::testing::TestWithParam<Backend> {
 protected:
  std::unique_ptr<Lidar> make(const WorldGeometry& g, const LidarConfig& c) {
    std::shared_ptr<RayCaster> caster;
    if (GetParam() == Backend::kBullet) {
      bullet_ = std::make_unique<testing::BulletWorld>(g);
      caster = std::make_shared<BulletRayCaster>(&bullet_->world);
    } else {
      caster = std::make_shared<EmbreeRayCaster>(g);
    }
    return std::make_unique<Lidar>(c, caster);
  }
  std::unique_ptr<testing::BulletWorld> bullet_;
};

// A wall (box) whose front face is the plane x = D, |y| <= W/2, 0 <= z <= H;
// the sensor sits at (0, 0, h0) with 0 < h0 < H, no ground. A beam with
// elevation e and azimuth a (cos a > 0) meets the plane x = D at
//   y = D tan a,  z = h0 + D tan e / cos a,  range = D / (cos e cos a);
// rays that miss the front face cannot hit any other face. So the beam
// returns iff |a| <= atan(W / (2D)), z in [0, H] and range <= range_max:
//   e > 0: cos a >= D tan e / (H - h0);  e < 0: cos a >= D tan|e| / h0;
//   range: cos a >= D / (range_max cos e).
// With azimuths k * step (k integer, 0 included) the count per channel is
// 2 floor(a_max / step) + 1 (0 if no azimuth qualifies).
struct Wall {
  double D = 10.0, W = 30.0, H = 6.0, h0 = 2.0, depth = 1.0;
  WorldGeometry world() const {
    WorldGeometry g;
    g.ground = false;
    g.obstacles.push_back(box(Vec3(depth, W, H), pose(Vec3(D + 0.5 * depth, 0, 0.5 * H))));
    return g;
  }
  int expected(double elev_deg, double step_deg, double range_max, double fov_half_deg = 180.0) const {
    const double e = elev_deg * kPi / 180.0;
    double cos_min = std::cos(std::atan(W / (2.0 * D)));
    if (e > 0) cos_min = std::max(cos_min, D * std::tan(e) / (H - h0));
    if (e < 0) cos_min = std::max(cos_min, D * std::tan(-e) / h0);
    cos_min = std::max(cos_min, D / (range_max * std::cos(e)));
    if (cos_min > 1.0) return 0;
    const double a_max = std::min(std::acos(cos_min) * 180.0 / kPi, fov_half_deg);
    return 2 * static_cast<int>(std::floor(a_max / step_deg + 1e-9)) + 1;
  }
};

TEST_P(LidarTest, WallReturnsPerChannelMatchGeometry) {
  const Wall wall;
  const LidarConfig cfg;
  auto lidar = make(wall.world(), cfg);
  const LidarScan s = lidar->scan(Vec3(0, 0, wall.h0), Mat3::Identity());
  EXPECT_EQ(s.rays, 28800);
  std::vector<int> per_channel(16, 0);
  for (size_t i = 0; i < s.points_W_m.size(); ++i) {
    ++per_channel[s.ring[i]];
    EXPECT_NEAR(s.points_W_m[i].x(), wall.D, 2e-3);
    EXPECT_EQ(s.object[i], 0);
  }
  int total = 0;
  for (int ch = 0; ch < 16; ++ch) {
    const int want = wall.expected(-15.0 + 2.0 * ch, cfg.azimuth_step_deg, cfg.range_max_m);
    EXPECT_EQ(per_channel[static_cast<size_t>(ch)], want) << "channel " << ch;
    total += want;
  }
  EXPECT_EQ(s.hits, total);
  EXPECT_GT(total, 1000);
  // The geometry really exercises the elevation cut-offs: the lowest beams miss.
  EXPECT_EQ(per_channel[0], 0);
  EXPECT_GT(per_channel[15], 0);
}

TEST_P(LidarTest, WallSeenThroughA30DegreeFov) {
  const Wall wall;
  LidarConfig cfg;
  cfg.fov_h_deg = 30.0;
  auto lidar = make(wall.world(), cfg);
  const LidarScan s = lidar->scan(Vec3(0, 0, wall.h0), Mat3::Identity());
  EXPECT_EQ(s.rays, 16 * 151);
  std::vector<int> per_channel(16, 0);
  for (size_t i = 0; i < s.points_W_m.size(); ++i) {
    ++per_channel[s.ring[i]];
    const double az = std::atan2(s.points_W_m[i].y(), s.points_W_m[i].x()) * 180.0 / kPi;
    EXPECT_LE(std::abs(az), 15.0 + 1e-6);
  }
  for (int ch = 0; ch < 16; ++ch) {
    EXPECT_EQ(per_channel[static_cast<size_t>(ch)],
              wall.expected(-15.0 + 2.0 * ch, cfg.azimuth_step_deg, cfg.range_max_m, 15.0))
        << "channel " << ch;
  }
}

TEST_P(LidarTest, RotatedSensorSeesRotatedWall) {
  // The same wall turned to face +y, seen by a sensor yawed by 90 deg.
  const Wall wall;
  WorldGeometry g;
  g.ground = false;
  g.obstacles.push_back(
      box(Vec3(wall.depth, wall.W, wall.H), pose(Vec3(0, wall.D + 0.5 * wall.depth, 0.5 * wall.H), kPi / 2)));
  auto lidar = make(g, LidarConfig{});
  const Mat3 R = Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()).toRotationMatrix();
  const LidarScan s = lidar->scan(Vec3(0, 0, wall.h0), R);
  int total = 0;
  for (int ch = 0; ch < 16; ++ch) total += wall.expected(-15.0 + 2.0 * ch, 0.2, 100.0);
  EXPECT_EQ(s.hits, total);
  for (const auto& p : s.points_W_m) EXPECT_NEAR(p.y(), wall.D, 2e-3);
}

TEST_P(LidarTest, TiltedSensorPointsAreInTheWorldFrame) {
  // Pitching the sensor down by 15 deg turns the top beam horizontal: it
  // lands on the wall at the sensor height.
  const Wall wall;
  auto lidar = make(wall.world(), LidarConfig{});
  const Mat3 R = Eigen::AngleAxisd(15.0 * kPi / 180.0, Vec3::UnitY()).toRotationMatrix();  // +pitch = nose down
  const LidarScan s = lidar->scan(Vec3(0, 0, wall.h0), R);
  bool found = false;
  for (size_t i = 0; i < s.points_W_m.size(); ++i) {
    if (s.ring[i] == 15 && std::abs(s.points_W_m[i].y()) < 1e-3) {
      EXPECT_NEAR(s.points_W_m[i].z(), wall.h0, 1e-3);
      EXPECT_NEAR(s.range_m[i], wall.D, 2e-3);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST_P(LidarTest, RaysWithoutReturnAreDropped) {
  WorldGeometry empty;
  empty.ground = false;
  auto lidar = make(empty, LidarConfig{});
  const LidarScan s = lidar->scan(Vec3(0, 0, 2), Mat3::Identity());
  EXPECT_EQ(s.rays, 28800);
  EXPECT_EQ(s.hits, 0);
  EXPECT_TRUE(s.points_W_m.empty());

  // Ground only, sensor at 2 m: a beam at -e reaches the ground at 2 / sin(e);
  // -1 deg needs 114.6 m > range_max, so only channels -15..-3 (7) return.
  WorldGeometry ground;
  ground.ground = true;
  auto lidar2 = make(ground, LidarConfig{});
  const LidarScan s2 = lidar2->scan(Vec3(0, 0, 2), Mat3::Identity());
  EXPECT_EQ(s2.hits, 7 * 1800);
  for (size_t i = 0; i < s2.points_W_m.size(); ++i) {
    EXPECT_LE(s2.ring[i], 6);
    EXPECT_NEAR(s2.points_W_m[i].z(), 0.0, 2e-3);
    EXPECT_EQ(s2.object[i], kHitGround);
  }
}

TEST_P(LidarTest, NoiseIsDeterministicAndHasTheRightStd) {
  const Wall wall;
  LidarConfig cfg;
  cfg.noise_std_m = 0.05;
  auto lidar = make(wall.world(), cfg);
  std::mt19937_64 a(42), b(42), c(43);
  const LidarScan s1 = lidar->scan(Vec3(0, 0, wall.h0), Mat3::Identity(), &a);
  const LidarScan s2 = lidar->scan(Vec3(0, 0, wall.h0), Mat3::Identity(), &b);
  const LidarScan s3 = lidar->scan(Vec3(0, 0, wall.h0), Mat3::Identity(), &c);
  ASSERT_EQ(s1.points_W_m.size(), s2.points_W_m.size());
  for (size_t i = 0; i < s1.points_W_m.size(); ++i) ASSERT_EQ(s1.points_W_m[i], s2.points_W_m[i]);
  ASSERT_FALSE(s1.points_W_m.empty());
  EXPECT_NE(s1.range_m[0], s3.range_m[0]);

  // Residual against the noiseless range D / (direction . x).
  double sum = 0.0, sum2 = 0.0;
  for (size_t i = 0; i < s1.points_W_m.size(); ++i) {
    const Vec3 d = (s1.points_W_m[i].cast<double>() - Vec3(0, 0, wall.h0)).normalized();
    const double err = s1.range_m[i] - wall.D / d.x();
    sum += err;
    sum2 += err * err;
  }
  const double n = static_cast<double>(s1.points_W_m.size());
  const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_GT(n, 5000);
  EXPECT_NEAR(mean, 0.0, 4.0 * 0.05 / std::sqrt(n) + 1e-4);
  EXPECT_NEAR(std, 0.05, 0.05 * 0.05);
  // Noise needs a generator.
  EXPECT_THROW(lidar->scan(Vec3(0, 0, wall.h0), Mat3::Identity(), nullptr), std::invalid_argument);
}

// Embree's ground hit against the slow obvious float computation, bit for
// bit: the world direction as Eigen multiplies R_WS (float) by
// float(d_S), then t = (0 - o_z) / d_z. From tilted poses, through cast()
// (doubles converted at each call) and through the Lidar's cast_scan (the
// pattern's floats), in every Embree mode.
TEST(EmbreeGround, RangeIsTheClosedFormOfEigensFloatDirectionBitForBit) {
  WorldGeometry ground;
  ground.ground = true;
  const ScanPattern pattern{LidarConfig{}};
  for (auto mode : {EmbreeRayCaster::Mode::kSingle, EmbreeRayCaster::Mode::kStream,
                    EmbreeRayCaster::Mode::kPacket16}) {
    EmbreeRayCaster caster(ground, mode);
    caster.set_layout(pattern.channels());
    for (int k = 0; k < 4; ++k) {
      const Vec3 o(3.0 * k - 4.0, 1.5 * k, 0.7 + 1.1 * k);
      const Mat3 R = testing::pose(o, 0.4 * k - 0.3, 0.15 * k - 0.2, 0.1 - 0.07 * k).linear();
      RayHits a, b;
      caster.cast(o, R, pattern.directions_S(), 100.0, &a);
      caster.cast_scan(o, R, pattern, 100.0, &b);
      const Eigen::Matrix3f Rf = R.cast<float>();
      const float oz = static_cast<float>(o.z());
      int hits = 0;
      for (size_t i = 0; i < pattern.directions_S().size(); ++i) {
        const Eigen::Vector3f d = Rf * pattern.directions_S()[i].cast<float>();
        const float t = (0.0f - oz) / d.z();
        const bool hit = d.z() < 0.0f && t <= 100.0f;
        ASSERT_EQ(a.object[i], hit ? kHitGround : kNoHit) << "ray " << i;
        ASSERT_EQ(b.object[i], a.object[i]) << "ray " << i;
        if (!hit) continue;
        ++hits;
        ASSERT_EQ(a.range_m[i], t) << "ray " << i;
        ASSERT_EQ(b.range_m[i], t) << "ray " << i;
      }
      EXPECT_GT(hits, 5000);
    }
  }
}

// The packet cull's test against the exact one: a segment that meets the
// scene's bounds (slab test in long double on the bounds themselves) is
// never reported as missing the grown box, whatever its direction (axis
// aligned ones, with d = 0 on a face, included); and one that passes the
// box 1 m away or more is reported as missing (the test does cull).
TEST(EmbreeCull, SegmentMayMeetNeverMissesWhatTheExactSlabTestMeets) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  // Distance of the segment from the box over 1025 samples (within
  // tfar / 2048 of the true distance).
  auto sampled_gap = [](const float lo[3], const float hi[3], const float o[3], const float d[3], float tfar) {
    long double best = 1e30L;
    for (int s = 0; s <= 1024; ++s) {
      const long double t = static_cast<long double>(tfar) * s / 1024.0L;
      long double g2 = 0.0L;
      for (int a = 0; a < 3; ++a) {
        const long double x = static_cast<long double>(o[a]) + t * d[a];
        const long double g = std::max({0.0L, static_cast<long double>(lo[a]) - x, x - static_cast<long double>(hi[a])});
        g2 += g * g;
      }
      best = std::min(best, std::sqrt(g2));
    }
    return best;
  };
  auto slab_meets = [](const float lo[3], const float hi[3], const float o[3], const float d[3], float tfar) {
    long double t0 = 0.0L, t1 = tfar;
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0f) {
        if (o[a] < lo[a] || o[a] > hi[a]) return false;
        continue;
      }
      const long double u = (static_cast<long double>(lo[a]) - o[a]) / d[a];
      const long double v = (static_cast<long double>(hi[a]) - o[a]) / d[a];
      t0 = std::max(t0, std::min(u, v));
      t1 = std::min(t1, std::max(u, v));
    }
    return t0 <= t1;
  };
  int meets = 0, far = 0;
  for (int trial = 0; trial < 8000; ++trial) {
    float lo[3], hi[3], o[3], d[3], aim[3];
    const float scale = trial % 4 == 0 ? 2000.0f : 60.0f;
    for (int a = 0; a < 3; ++a) {
      const float c = scale * U(rng), h = 0.05f + 5.0f * (1.0f + U(rng));
      lo[a] = c - h;
      hi[a] = c + h;
      o[a] = c + (trial % 3 == 0 ? 1.5f * scale : 40.0f) * U(rng);
      aim[a] = c + (h + 0.5f) * U(rng);  // in the box or up to 0.5 m outside it
      d[a] = trial % 2 == 0 ? aim[a] - o[a] : U(rng);
    }
    if (trial % 5 == 1) d[trial % 3] = 0.0f;           // parallel to a slab
    if (trial % 7 == 2) o[trial % 3] = lo[trial % 3];  // and on its face
    if (trial % 11 == 3) d[(trial + 1) % 3] = d[trial % 3] = 0.0f;
    const float n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(n > 0.0f)) continue;
    for (float& x : d) x /= n;
    const float tfar = 100.0f * (0.5f + 0.5f * U(rng));
    const embree_rays::CullBox b = embree_rays::cull_box(lo, hi, o, 100.0f);
    const bool may = embree_rays::segment_may_meet(b, o[0], o[1], o[2], d[0], d[1], d[2], tfar);
    if (slab_meets(lo, hi, o, d, tfar)) {
      ++meets;
      ASSERT_TRUE(may) << "trial " << trial;
    } else if (sampled_gap(lo, hi, o, d, tfar) > 1.0L) {
      ++far;
      ASSERT_FALSE(may) << "trial " << trial;
    }
  }
  EXPECT_GT(meets, 1000);
  EXPECT_GT(far, 1000);
  // An empty scene's box meets nothing; its bounds come as lo > hi.
  const float elo[3] = {1.0f, 1.0f, 1.0f}, ehi[3] = {-1.0f, -1.0f, -1.0f}, zero[3] = {0.0f, 0.0f, 0.0f};
  const embree_rays::CullBox empty = embree_rays::cull_box(elo, ehi, zero, 100.0f);
  EXPECT_TRUE(empty.empty);
  EXPECT_FALSE(empty.contains(0.0f, 0.0f, 0.0f));
  EXPECT_FALSE(embree_rays::segment_may_meet(empty, 0, 0, 0, 1, 0, 0, 100.0f));
}

// The scan's returns against the slow obvious loop over the caster's hits:
// every ray with a hit in (0, range_max], in ray order, its point as Eigen's
// expression, its ring, range and object. A tilted sensor among a wall, a
// box and the ground, so that hits, misses and out-of-range returns mix.
TEST(Lidar, ScanKeepsExactlyTheReturnsInRangeInRayOrder) {
  WorldGeometry g;
  g.ground = true;
  g.obstacles.push_back(box(Vec3(1.0, 30.0, 6.0), pose(Vec3(10.5, 0, 3.0))));
  g.obstacles.push_back(box(Vec3(2.0, 2.0, 2.0), pose(Vec3(-4.0, 3.0, 1.0))));
  LidarConfig c;
  c.range_max_m = 12.0;
  auto caster = std::make_shared<EmbreeRayCaster>(g);
  Lidar lidar(c, caster);
  const Vec3 o(0.5, -1.0, 2.0);
  const Mat3 R = pose(o, 0.1, -0.05, 0.3).linear();
  const LidarScan scan = lidar.scan(o, R);
  RayHits hits;
  caster->cast_scan(o, R, lidar.pattern(), c.range_max_m, &hits);
  const auto& dirs = lidar.pattern().directions_S();
  const int channels = lidar.pattern().channels();
  size_t k = 0;
  int misses = 0;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const double r = hits.range_m[i];
    if (hits.object[i] == kNoHit || !(r > 0.0 && r <= c.range_max_m)) {
      ++misses;
      continue;
    }
    ASSERT_LT(k, scan.points_W_m.size());
    const Eigen::Vector3f want = (o + r * (R * dirs[i])).cast<float>();
    ASSERT_EQ(std::memcmp(want.data(), scan.points_W_m[k].data(), 3 * sizeof(float)), 0) << "ray " << i;
    EXPECT_EQ(scan.ring[k], static_cast<std::uint16_t>(static_cast<int>(i) % channels));
    EXPECT_EQ(scan.range_m[k], hits.range_m[i]);
    EXPECT_EQ(scan.object[k], hits.object[i]);
    ++k;
  }
  EXPECT_EQ(k, scan.points_W_m.size());
  EXPECT_EQ(scan.hits, static_cast<int>(k));
  EXPECT_GT(k, 5000u);
  EXPECT_GT(misses, 5000);
}

// 7 channels over 24 x 200 deg at 0.3 deg, 30 m.
LidarConfig seven_channels() {
  LidarConfig c;
  c.range_max_m = 30.0;
  c.channels = 7;
  c.fov_v_deg = 24.0;
  c.fov_h_deg = 200.0;
  c.azimuth_step_deg = 0.3;
  return c;
}

// The scan's returns against the slow obvious loop over the caster's hits
// (see above), for a pattern of 7 channels over a partial FOV: the column
// and channel Lidar::scan derives from a ray's index, for a channel count
// that is not a power of two.
TEST(Lidar, ScanOfSevenChannelsKeepsEveryReturnWithItsRing) {
  WorldGeometry g;
  g.ground = true;
  g.obstacles.push_back(box(Vec3(1.0, 30.0, 6.0), pose(Vec3(10.5, 0, 3.0))));
  const LidarConfig c = seven_channels();
  auto caster = std::make_shared<EmbreeRayCaster>(g);
  Lidar lidar(c, caster);
  const Vec3 o(0.5, -1.0, 2.0);
  const Mat3 R = pose(o, 0.05, 0.1, -0.2).linear();
  const LidarScan scan = lidar.scan(o, R);
  RayHits hits;
  caster->cast_scan(o, R, lidar.pattern(), c.range_max_m, &hits);
  const auto& dirs = lidar.pattern().directions_S();
  size_t k = 0;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const double r = hits.range_m[i];
    if (hits.object[i] == kNoHit || !(r > 0.0 && r <= c.range_max_m)) continue;
    ASSERT_LT(k, scan.points_W_m.size());
    const Eigen::Vector3f want = (o + r * (R * dirs[i])).cast<float>();
    ASSERT_EQ(std::memcmp(want.data(), scan.points_W_m[k].data(), 3 * sizeof(float)), 0) << "ray " << i;
    ASSERT_EQ(scan.ring[k], static_cast<std::uint16_t>(i % 7)) << "ray " << i;
    EXPECT_EQ(scan.range_m[k], hits.range_m[i]);
    EXPECT_EQ(scan.object[k], hits.object[i]);
    ++k;
  }
  EXPECT_EQ(k, scan.points_W_m.size());
  EXPECT_GT(k, 1000u);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Every vector level this CPU runs gives the baseline's scan bit for bit:
// points, rings, ranges, objects, with and without noise, for the VLP-16,
// 7 channels over a partial FOV (counts of returns that are not whole
// vector steps) and 40 channels (beyond the factors a register holds). The two tests above check the CPU's best level
// against Eigen's expression.
TEST(Lidar, EveryVectorLevelGivesTheBaselineScan) {
  if (simd_supported() == SimdLevel::kBaseline) GTEST_SKIP() << "this CPU has no vector level beyond the baseline";
  const WorldGeometry g = testing::mixed_world(7);
  LidarConfig vlp16;
  const LidarConfig seven = seven_channels();
  LidarConfig many = vlp16;  // more channels than a register of factors holds
  many.channels = 40;
  many.fov_v_deg = 40.0;
  many.azimuth_step_deg = 0.5;
  for (LidarConfig c : {vlp16, seven, many}) {
    for (double noise : {0.0, 0.02}) {
      c.noise_std_m = noise;
      Lidar baseline(c, std::make_shared<EmbreeRayCaster>(g));
      Lidar vector(c, std::make_shared<EmbreeRayCaster>(g));
      ASSERT_EQ(baseline.set_simd(SimdLevel::kBaseline), SimdLevel::kBaseline);
      for (SimdLevel level : {SimdLevel::kAvx2, SimdLevel::kAvx512}) {
        if (vector.set_simd(level) != level) continue;
        std::mt19937_64 rng_a(5), rng_b(5);
        for (const Vec3& o : {Vec3(0, 0, 2), Vec3(3, -2, 1.2), Vec3(-20, -15, 6)}) {
          const Mat3 R = pose(o, 0.7, 0.1, -0.05).linear();
          LidarScan a, b;
          baseline.scan(o, R, &rng_a, &a);
          vector.scan(o, R, &rng_b, &b);
          const std::string at = std::string(simd_name(level)) + ", noise " + std::to_string(noise);
          EXPECT_GT(a.hits, 1000) << at;
          EXPECT_EQ(a.hits, b.hits) << at;
          EXPECT_TRUE(same_bits(a.points_W_m, b.points_W_m)) << at;
          EXPECT_TRUE(same_bits(a.ring, b.ring)) << at;
          EXPECT_TRUE(same_bits(a.range_m, b.range_m)) << at;
          EXPECT_TRUE(same_bits(a.object, b.object)) << at;
        }
      }
    }
  }
}

// A caster that gives preset hits, whatever the rays.
class PresetCaster final : public RayCaster {
 public:
  explicit PresetCaster(RayHits hits) : hits_(std::move(hits)) {}
  void cast(const Vec3&, const Mat3&, const std::vector<Vec3>& dirs_S, double, RayHits* out) override {
    *out = hits_;
    out->range_m.resize(dirs_S.size(), std::numeric_limits<float>::infinity());
    out->object.resize(dirs_S.size(), kNoHit);
  }
  void set_time(double) override {}
  const char* name() const override { return "preset"; }

 private:
  RayHits hits_;
};

// Which rays are returns, at every level, against the rule itself: a hit
// whose range r has r > 0 and r <= range_max in double. The ranges are a
// seeded mix of the edge cases (exactly range_max, the floats on either
// side of it, 0, -0, negative, NaN, infinity) and ordinary values, on hits,
// the ground and misses, densely and sparsely; the points at every level
// are the baseline's.
// hit_one_in: about one ray in this many hits (1: three in four; 16: the
// returns lie columns apart, the points' factors then come from gathers).
void returns_are_the_hits_in_zero_to(double range_max, unsigned hit_one_in) {
  LidarConfig c;
  c.range_max_m = range_max;
  const ScanPattern pattern(c);
  const float max_f = static_cast<float>(c.range_max_m);
  const float edges[] = {max_f,
                         std::nextafter(max_f, 0.0f),
                         std::nextafter(max_f, 100.0f),
                         0.0f,
                         -0.0f,
                         -1.0f,
                         std::numeric_limits<float>::denorm_min(),
                         std::numeric_limits<float>::quiet_NaN(),
                         std::numeric_limits<float>::infinity()};
  std::mt19937_64 rng(3);
  RayHits hits;
  for (int i = 0; i < pattern.rays(); ++i) {
    const auto pick = rng() % 16;
    hits.range_m.push_back(pick < 9 ? edges[pick] : static_cast<float>(rng() % 5000) * 0.01f);
    const auto what = rng() % 4;
    const bool hit = hit_one_in <= 1 || rng() % hit_one_in == 0;
    hits.object.push_back(what == 0 || !hit ? kNoHit : what == 1 ? kHitGround : static_cast<int>(rng() % 7));
  }
  std::vector<size_t> want;
  for (size_t i = 0; i < hits.range_m.size(); ++i) {
    const double r = hits.range_m[i];
    if (hits.object[i] != kNoHit && r > 0.0 && r <= c.range_max_m) want.push_back(i);
  }
  ASSERT_GT(want.size(), 5000u / hit_one_in);
  Lidar baseline(c, std::make_shared<PresetCaster>(hits));
  baseline.set_simd(SimdLevel::kBaseline);
  const Mat3 R = pose(Vec3::Zero(), 0.4, 0.1, -0.2).linear();
  const LidarScan base = baseline.scan(Vec3(1, 2, 3), R);
  for (SimdLevel level : {SimdLevel::kBaseline, SimdLevel::kAvx2, SimdLevel::kAvx512}) {
    Lidar lidar(c, std::make_shared<PresetCaster>(hits));
    if (lidar.set_simd(level) != level) continue;
    const LidarScan scan = lidar.scan(Vec3(1, 2, 3), R);
    ASSERT_EQ(scan.points_W_m.size(), base.points_W_m.size());
    EXPECT_TRUE(same_bits(scan.points_W_m, base.points_W_m)) << simd_name(level);
    ASSERT_EQ(scan.range_m.size(), want.size()) << simd_name(level);
    for (size_t k = 0; k < want.size(); ++k) {
      ASSERT_EQ(std::memcmp(&scan.range_m[k], &hits.range_m[want[k]], sizeof(float)), 0)
          << simd_name(level) << " " << k;
      ASSERT_EQ(scan.object[k], hits.object[want[k]]) << simd_name(level) << " " << k;
      ASSERT_EQ(scan.ring[k], want[k] % 16) << simd_name(level) << " " << k;
    }
  }
}

TEST(Lidar, ReturnsAreTheHitsInZeroToRangeMaxAtEveryLevel) {
  for (double range_max : {40.0, 37.3}) {  // a float, and not one (the double compare matters)
    for (unsigned hit_one_in : {1u, 16u}) {
      SCOPED_TRACE(std::to_string(range_max) + " m, one ray in " + std::to_string(hit_one_in));
      returns_are_the_hits_in_zero_to(range_max, hit_one_in);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, LidarTest, ::testing::Values(Backend::kBullet, Backend::kEmbree),
                         [](const ::testing::TestParamInfo<Backend>& i) {
                           return std::string(i.param == Backend::kBullet ? "Bullet" : "Embree");
                         });

}  // namespace
}  // namespace apfsim::sim
