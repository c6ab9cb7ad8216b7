// The PCD writer's files load in PCL (the only test TU that includes PCL).
#include "sim/lidar/embree_ray_caster.hpp"
#include "sim/lidar/lidar.hpp"
#include "sim/lidar/pcd_writer.hpp"
#include "../lidar/test_worlds.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

namespace apfsim::sim {
namespace {

std::string temp_path(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/apfsim_" + std::to_string(::getpid()) + "_" + name;
}

void expect_roundtrip(const std::vector<Eigen::Vector3f>& pts, PcdFormat format, const std::string& name) {
  const std::string path = temp_path(name);
  ASSERT_TRUE(write_pcd(path, pts, format).ok());
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile<pcl::PointXYZ>(path, cloud), 0);
  ASSERT_EQ(cloud.size(), pts.size());
  EXPECT_EQ(cloud.width, pts.size());
  EXPECT_EQ(cloud.height, 1u);
  for (size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(cloud[i].x, pts[i].x()) << i;  // bit-exact (ASCII uses %.9g)
    ASSERT_EQ(cloud[i].y, pts[i].y()) << i;
    ASSERT_EQ(cloud[i].z, pts[i].z()) << i;
  }
  std::remove(path.c_str());
}

TEST(PcdWriter, SimulatedScanRoundTripsThroughPcl) {
  const WorldGeometry g = testing::mixed_world(5);
  Lidar lidar(LidarConfig{}, std::make_shared<EmbreeRayCaster>(g));
  const LidarScan s = lidar.scan(Vec3(0, 0, 2), Mat3::Identity());
  ASSERT_GT(s.hits, 1000);
  expect_roundtrip(s.points_W_m, PcdFormat::kBinary, "scan_bin.pcd");
  expect_roundtrip(s.points_W_m, PcdFormat::kAscii, "scan_ascii.pcd");
}

TEST(PcdWriter, AwkwardValuesAndEmptyCloud) {
  const std::vector<Eigen::Vector3f> pts = {Eigen::Vector3f(1e-30f, -0.0f, 123456.789f),
                                            Eigen::Vector3f(-3.4e38f, 1.17549435e-38f, 0.1f)};
  expect_roundtrip(pts, PcdFormat::kAscii, "awkward_ascii.pcd");
  expect_roundtrip(pts, PcdFormat::kBinary, "awkward_bin.pcd");
  const std::string path = temp_path("empty.pcd");
  ASSERT_TRUE(write_pcd(path, {}, PcdFormat::kAscii).ok());
  std::ifstream f(path);
  std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("POINTS 0\n"), std::string::npos);
  std::remove(path.c_str());
}

TEST(PcdWriter, UnwritablePathIsAnError) {
  const Status s = write_pcd("/nonexistent-dir/x.pcd", {Eigen::Vector3f(1, 2, 3)});
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("/nonexistent-dir/x.pcd"), std::string::npos);
}

}  // namespace
}  // namespace apfsim::sim
