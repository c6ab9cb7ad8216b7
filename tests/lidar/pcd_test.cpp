// The PCD reader against the writer: binary and ascii round trips, and the
// headers it refuses.
#include "sim/lidar/pcd_reader.hpp"
#include "sim/lidar/pcd_writer.hpp"

#include "support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace apfsim::sim {
namespace {

std::vector<Eigen::Vector3f> random_cloud(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-100.f, 100.f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  return pts;
}

TEST(Pcd, BinaryAndAsciiRoundTripBitForBit) {
  const auto pts = random_cloud(1000, 3);
  for (PcdFormat f : {PcdFormat::kBinary, PcdFormat::kAscii}) {
    const std::string path = (test::scratch_root() / (f == PcdFormat::kBinary ? "b.pcd" : "a.pcd")).string();
    ASSERT_TRUE(write_pcd(path, pts, f).ok());
    std::vector<Eigen::Vector3f> back;
    const Status st = read_pcd(path, &back);
    ASSERT_TRUE(st.ok()) << st.message;
    EXPECT_EQ(back, pts);
  }
}

TEST(Pcd, AnEmptyCloudReadsAsEmpty) {
  const std::string path = (test::scratch_root() / "empty.pcd").string();
  ASSERT_TRUE(write_pcd(path, {}).ok());
  std::vector<Eigen::Vector3f> back{Eigen::Vector3f::Ones()};
  EXPECT_TRUE(read_pcd(path, &back).ok());
  EXPECT_TRUE(back.empty());
}

TEST(Pcd, GivenOtherFieldsThenTheMessageNamesTheLine) {
  const std::string path = test::write_scratch("pcd", "rgb.pcd",
                                               "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\n"
                                               "COUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 4\n");
  std::vector<Eigen::Vector3f> back;
  const Status st = read_pcd(path, &back);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.message, path + ": FIELDS is 'x y z rgb', expected 'x y z'");
}

TEST(Pcd, GivenTruncatedBinaryDataThenItSaysSo) {
  const auto pts = random_cloud(10, 4);
  const std::string path = (test::scratch_root() / "cut.pcd").string();
  ASSERT_TRUE(write_pcd(path, pts).ok());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);
  std::vector<Eigen::Vector3f> back;
  const Status st = read_pcd(path, &back);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("fewer than POINTS 10 points"), std::string::npos) << st.message;
  EXPECT_TRUE(back.empty());
}

TEST(Pcd, GivenAMissingFileThenItSaysSo) {
  std::vector<Eigen::Vector3f> back;
  EXPECT_EQ(read_pcd("/nonexistent/x.pcd", &back).message, "/nonexistent/x.pcd: not found or unreadable");
}

}  // namespace
}  // namespace apfsim::sim

namespace apfsim::sim {
namespace {

TEST(Pcd, GivenAHugePointCountThenItFailsWithoutAllocatingIt) {
  for (const char* data : {"binary", "ascii"}) {
    const std::string path = test::write_scratch("pcd", std::string("huge_") + data + ".pcd",
                                                 std::string("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                                             "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 99999999999\nDATA ") +
                                                     data + "\n1 2 3\n");
    std::vector<Eigen::Vector3f> back;
    const Status st = read_pcd(path, &back);
    EXPECT_FALSE(st.ok()) << data;
    EXPECT_TRUE(back.empty());
  }
}

}  // namespace
}  // namespace apfsim::sim
