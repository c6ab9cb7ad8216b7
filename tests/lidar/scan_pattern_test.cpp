#include "sim/lidar/scan_pattern.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <set>
#include <stdexcept>

namespace apfsim::sim {
namespace {

TEST(ScanPattern, Vlp16Elevations) {
  const ScanPattern p{LidarConfig{}};
  ASSERT_EQ(p.channels(), 16);
  for (int ch = 0; ch < 16; ++ch) EXPECT_NEAR(p.elevation_deg(ch), -15.0 + 2.0 * ch, 1e-12) << ch;
  for (int ray = 0; ray < p.rays(); ray += 97) {
    const Vec3& d = p.directions_S()[static_cast<size_t>(ray)];
    EXPECT_NEAR(std::asin(d.z()) * 180.0 / kPi, p.elevation_deg(p.channel_of(ray)), 1e-9);
  }
}

TEST(ScanPattern, Vlp16HasNoDuplicateAzimuthAt360) {
  const ScanPattern p{LidarConfig{}};
  EXPECT_EQ(p.columns(), 1800);
  EXPECT_EQ(p.rays(), 28800);
  EXPECT_NEAR(p.azimuth_deg(0), -180.0, 1e-12);
  EXPECT_NEAR(p.azimuth_deg(1799), 179.8, 1e-9);
  std::set<long> distinct;
  for (double a : p.azimuths_deg()) distinct.insert(std::lround(a * 1000.0));
  EXPECT_EQ(distinct.size(), 1800u);
  // Forward (azimuth 0) is a column.
  EXPECT_EQ(distinct.count(0), 1u);
}

TEST(ScanPattern, DirectionsAreUnitAndLaidOutColumnMajor) {
  const ScanPattern p{LidarConfig{}};
  for (int ray = 0; ray < p.rays(); ++ray) {
    const Vec3& d = p.directions_S()[static_cast<size_t>(ray)];
    ASSERT_NEAR(d.norm(), 1.0, 1e-12);
    const double az = std::atan2(d.y(), d.x()) * 180.0 / kPi;
    ASSERT_NEAR(wrap_angle_rad((az - p.azimuth_deg(p.column_of(ray))) * kPi / 180.0), 0.0, 1e-9);
  }
  EXPECT_EQ(p.channel_of(17), 1);
  EXPECT_EQ(p.column_of(17), 1);
}

TEST(ScanPattern, PartialFovIsCentredOnForward) {
  LidarConfig c;
  c.fov_h_deg = 30.0;
  const ScanPattern p{c};
  EXPECT_EQ(p.columns(), 151);
  EXPECT_NEAR(p.azimuth_deg(0), -15.0, 1e-9);
  EXPECT_NEAR(p.azimuth_deg(75), 0.0, 1e-9);
  EXPECT_NEAR(p.azimuth_deg(150), 15.0, 1e-9);
}

TEST(ScanPattern, SingleChannelIsHorizontal) {
  LidarConfig c;
  c.channels = 1;
  c.fov_v_deg = 0.0;
  c.azimuth_step_deg = 1.0;
  const ScanPattern p{c};
  EXPECT_EQ(p.rays(), 360);
  EXPECT_DOUBLE_EQ(p.elevation_deg(0), 0.0);
}

TEST(ScanPattern, InvalidConfigsAreRejected) {
  auto rejects = [](auto mutate) {
    LidarConfig c;
    mutate(c);
    EXPECT_FALSE(validate(c).ok());
    EXPECT_THROW(ScanPattern{c}, std::invalid_argument);
  };
  rejects([](LidarConfig& c) { c.channels = 0; });
  rejects([](LidarConfig& c) { c.azimuth_step_deg = 0.0; });
  rejects([](LidarConfig& c) { c.fov_h_deg = 361.0; });
  rejects([](LidarConfig& c) { c.fov_v_deg = -1.0; });
  rejects([](LidarConfig& c) { c.range_max_m = 0.0; });
  rejects([](LidarConfig& c) { c.noise_std_m = -0.1; });
  EXPECT_TRUE(validate(LidarConfig{}).ok());
}

// A pattern unlike the VLP-16's: 7 channels over 21 deg, 272 columns over
// 95 deg.
LidarConfig seven_channels_over_95_deg() {
  LidarConfig c;
  c.channels = 7;
  c.fov_v_deg = 21.0;
  c.fov_h_deg = 95.0;
  c.azimuth_step_deg = 0.35;
  return c;
}

// Lidar::scan rebuilds each direction from the four factor tables: they
// must give directions_S() bit for bit, and be the cos/sin of the angles.
TEST(ScanPattern, FactorTablesRebuildEveryDirectionBitForBit) {
  const LidarConfig partial = seven_channels_over_95_deg();
  for (const LidarConfig& c : {LidarConfig{}, partial}) {
    const ScanPattern p(c);
    ASSERT_EQ(p.cos_elevation().size(), static_cast<size_t>(p.channels()));
    ASSERT_EQ(p.cos_azimuth().size(), static_cast<size_t>(p.columns()));
    for (int ch = 0; ch < p.channels(); ++ch) {
      EXPECT_NEAR(p.cos_elevation()[static_cast<size_t>(ch)], std::cos(p.elevation_deg(ch) * kPi / 180.0), 1e-15);
      EXPECT_NEAR(p.sin_elevation()[static_cast<size_t>(ch)], std::sin(p.elevation_deg(ch) * kPi / 180.0), 1e-15);
    }
    for (int col = 0; col < p.columns(); ++col) {
      const size_t c_i = static_cast<size_t>(col);
      EXPECT_NEAR(p.cos_azimuth()[c_i], std::cos(p.azimuth_deg(col) * kPi / 180.0), 1e-15);
      EXPECT_NEAR(p.sin_azimuth()[c_i], std::sin(p.azimuth_deg(col) * kPi / 180.0), 1e-15);
      for (int ch = 0; ch < p.channels(); ++ch) {
        const size_t e = static_cast<size_t>(ch);
        const Vec3 d(p.cos_elevation()[e] * p.cos_azimuth()[c_i], p.cos_elevation()[e] * p.sin_azimuth()[c_i],
                     p.sin_elevation()[e]);
        const Vec3& want = p.directions_S()[static_cast<size_t>(col * p.channels() + ch)];
        ASSERT_EQ(std::memcmp(d.data(), want.data(), sizeof(Vec3)), 0) << "column " << col << " channel " << ch;
      }
    }
  }
}

// The blocked float directions are directions_S_f() reordered, block by
// block and channel by channel, for the whole blocks of 16 columns only
// (the VLP-16's 1800 columns: 112 blocks, the last 8 columns left out; a
// partial FOV of 272 columns: 17 blocks, none left out).
TEST(ScanPattern, BlockedDirectionsAreTheFloatDirectionsChannelByChannel) {
  const LidarConfig partial = seven_channels_over_95_deg();
  for (const LidarConfig& c : {LidarConfig{}, partial}) {
    const ScanPattern p(c);
    const size_t per = static_cast<size_t>(p.channels()), blocks = static_cast<size_t>(p.columns()) / 16;
    const DirectionsF& f = p.directions_S_f();
    const DirectionsF& b = p.directions_S_f_blocked();
    ASSERT_EQ(b.x.size(), blocks * 16 * per);
    ASSERT_EQ(b.y.size(), b.x.size());
    ASSERT_EQ(b.z.size(), b.x.size());
    for (size_t blk = 0; blk < blocks; ++blk) {
      for (size_t ch = 0; ch < per; ++ch) {
        for (size_t k = 0; k < 16; ++k) {
          const size_t at = (blk * per + ch) * 16 + k, ray = (blk * 16 + k) * per + ch;
          ASSERT_EQ(b.x[at], f.x[ray]) << at;
          ASSERT_EQ(b.y[at], f.y[ray]) << at;
          ASSERT_EQ(b.z[at], f.z[ray]) << at;
        }
      }
    }
  }
  EXPECT_EQ(ScanPattern(LidarConfig{}).directions_S_f_blocked().x.size(), 112u * 16u * 16u);
  EXPECT_EQ(ScanPattern(partial).directions_S_f_blocked().x.size(), 17u * 16u * 7u);
}

}  // namespace
}  // namespace apfsim::sim
