#include "perception/clustering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>

namespace apfsim::perception {
namespace {

using Cloud = std::vector<Eigen::Vector3f>;

Cloud blob(const Vec3& c, double sigma, int n, std::mt19937_64* rng) {
  std::normal_distribution<double> N(0.0, sigma);
  Cloud out;
  for (int i = 0; i < n; ++i) out.emplace_back((c + Vec3(N(*rng), N(*rng), N(*rng))).cast<float>());
  return out;
}

Vec3 mean(const Cloud& c) {
  Vec3 s = Vec3::Zero();
  for (const auto& p : c) s += p.cast<double>();
  return s / static_cast<double>(c.size());
}

class ClusteringTest : public ::testing::TestWithParam<ClusteringBackend> {};

TEST_P(ClusteringTest, SeparatedBlobsGiveOneClusterEachWithCorrectSummary) {
  std::mt19937_64 rng(1);
  const std::vector<Vec3> centres = {Vec3(5, 0, 2), Vec3(-8, 3, 1.5), Vec3(0, 12, 3), Vec3(20, -20, 5)};
  const std::vector<int> sizes = {200, 50, 120, 80};
  Cloud all;
  std::vector<Cloud> blobs;
  for (size_t b = 0; b < centres.size(); ++b) {
    blobs.push_back(blob(centres[b], 0.2, sizes[b], &rng));
    all.insert(all.end(), blobs.back().begin(), blobs.back().end());
  }
  ClusteringConfig cfg;
  cfg.ground_removal = false;
  cfg.tolerance_m = 0.8;
  const Vec3 sensor(0, 0, 1);
  const auto obs = cluster(all, sensor, cfg, GetParam());
  ASSERT_EQ(obs.size(), 4u);
  for (size_t b = 0; b < 4; ++b) {  // ordered by smallest point index = blob order
    EXPECT_EQ(obs[b].points, sizes[b]);
    EXPECT_LT((obs[b].centroid_W_m - mean(blobs[b])).norm(), 1e-9);
    EXPECT_LT((obs[b].centroid_W_m - centres[b]).norm(), 0.1);
    double best = 1e30;
    Vec3 lo = Vec3::Constant(1e30), hi = Vec3::Constant(-1e30);
    for (const auto& p : blobs[b]) {
      const Vec3 q = p.cast<double>();
      best = std::min(best, (q - sensor).norm());
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    EXPECT_DOUBLE_EQ((obs[b].nearest_W_m - sensor).norm(), best);
    EXPECT_EQ(obs[b].min_W_m, lo);
    EXPECT_EQ(obs[b].max_W_m, hi);
  }
}

TEST_P(ClusteringTest, BlobsCloserThanTheToleranceMerge) {
  // Two lines of points 0.3 m apart; the gap between them is 0.9 m.
  Cloud c;
  for (int i = 0; i < 10; ++i) c.emplace_back(0.3f * static_cast<float>(i), 0.0f, 1.0f);
  for (int i = 0; i < 10; ++i) c.emplace_back(2.7f + 0.9f + 0.3f * static_cast<float>(i), 0.0f, 1.0f);
  auto parts = euclidean_clusters(c, 1.0, 1, 1000, GetParam());
  EXPECT_EQ(parts.size(), 1u);
  parts = euclidean_clusters(c, 0.8, 1, 1000, GetParam());
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].front(), 0);
  EXPECT_EQ(parts[1].front(), 10);
}

TEST_P(ClusteringTest, NeighbourTestIsStrictLikePcl) {
  // Exactly tolerance apart: not neighbours (PCL: squared distance < r^2).
  Cloud c = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(1, 0.5f, 0)};
  auto parts = euclidean_clusters(c, 1.0, 1, 100, GetParam());
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0], std::vector<int>({0}));
  EXPECT_EQ(parts[1], std::vector<int>({1, 2}));
  // One float ulp below: neighbours.
  c[1].x() = std::nextafter(1.0f, 0.0f);
  parts = euclidean_clusters(c, 1.0, 1, 100, GetParam());
  EXPECT_EQ(parts.size(), 1u);
}

TEST_P(ClusteringTest, SizeLimitsDropClustersLikePcl) {
  std::mt19937_64 rng(3);
  Cloud c = blob(Vec3(0, 0, 0), 0.1, 3, &rng);
  Cloud b = blob(Vec3(10, 0, 0), 0.1, 10, &rng);
  Cloud a = blob(Vec3(-10, 0, 0), 0.1, 30, &rng);
  c.insert(c.end(), b.begin(), b.end());
  c.insert(c.end(), a.begin(), a.end());
  auto parts = euclidean_clusters(c, 0.5, 5, 20, GetParam());
  ASSERT_EQ(parts.size(), 1u);  // the 3- and 30-point clusters are dropped, not split
  EXPECT_EQ(parts[0].size(), 10u);
  EXPECT_EQ(parts[0].front(), 3);
  EXPECT_EQ(euclidean_clusters(c, 0.5, 1, 1000, GetParam()).size(), 3u);
}

TEST_P(ClusteringTest, DuplicatePointsAndDegenerateInputs) {
  Cloud c = {Eigen::Vector3f(1, 1, 1), Eigen::Vector3f(1, 1, 1), Eigen::Vector3f(1, 1, 1), Eigen::Vector3f(5, 5, 5)};
  auto parts = euclidean_clusters(c, 0.1, 1, 100, GetParam());
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0], std::vector<int>({0, 1, 2}));
  EXPECT_TRUE(euclidean_clusters({}, 1.0, 1, 100, GetParam()).empty());
  EXPECT_TRUE(euclidean_clusters(c, 0.0, 1, 100, GetParam()).empty());
  EXPECT_TRUE(euclidean_clusters(c, -1.0, 1, 100, GetParam()).empty());
}

TEST_P(ClusteringTest, GroundRemoval) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> Z(0.0, 0.2);
  Cloud c;
  // Ground returns on a 0.3 m grid (connected at tolerance 0.5), 0..0.2 m high.
  for (int i = 0; i < 67; ++i) {
    for (int j = 0; j < 67; ++j) c.emplace_back(Vec3(-10 + 0.3 * i, -10 + 0.3 * j, Z(rng)).cast<float>());
  }
  const int ground = static_cast<int>(c.size());
  Cloud pole;
  for (int i = 0; i < 40; ++i) pole.emplace_back(3.0f, 4.0f, 0.1f * static_cast<float>(i));  // 0 .. 3.9 m
  c.insert(c.end(), pole.begin(), pole.end());
  ClusteringConfig cfg;
  cfg.tolerance_m = 0.5;
  const auto obs = cluster(c, Vec3(0, 0, 2), cfg, GetParam());
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_EQ(obs[0].points, 37);  // pole samples 3..39 (0.1f * 3 == 0.3f is kept)
  EXPECT_NEAR(obs[0].centroid_W_m.x(), 3.0, 1e-6);
  EXPECT_NEAR(obs[0].centroid_W_m.y(), 4.0, 1e-6);
  EXPECT_GE(obs[0].min_W_m.z(), 0.3 - 1e-6);
  cfg.ground_removal = false;
  const auto all = cluster(c, Vec3(0, 0, 2), cfg, GetParam());
  ASSERT_EQ(all.size(), 1u);  // the dense ground connects everything
  EXPECT_EQ(all[0].points, ground + 40);
}

TEST_P(ClusteringTest, VoxelFilterReplacesCellsByCentroids) {
  Cloud c;
  for (int i = 0; i < 10; ++i) c.emplace_back(0.01f * static_cast<float>(i) + 0.05f, 0.05f, 1.05f);  // one 0.2 m cell
  c.emplace_back(0.45f, 0.05f, 1.05f);  // another cell
  ClusteringConfig cfg;
  cfg.voxel_m = 0.2;
  cfg.ground_removal = false;
  const Cloud v = preprocess(c, cfg);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0].x(), 0.095f, 1e-6f);
  EXPECT_NEAR(v[1].x(), 0.45f, 1e-6f);
  cfg.min_points = 1;
  cfg.tolerance_m = 0.5;
  const auto obs = cluster(c, Vec3::Zero(), cfg, GetParam());
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_EQ(obs[0].points, 2);
}

// The point filter (finite, and z >= ground_height_m when ground removal
// is on) at every vector level this CPU runs against the rule itself, point
// by point: NaN and infinities in each coordinate, z exactly at the
// threshold and the floats beside it, clouds of every length to 70 and one
// of 20,000; with and without ground removal and the voxel filter.
TEST(Preprocess, EveryVectorLevelKeepsThePointsTheRuleKeeps) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  ClusteringConfig removal;
  const float z0 = static_cast<float>(removal.ground_height_m);
  const float specials[] = {nan, inf, -inf, z0, std::nextafter(z0, 0.0f), std::nextafter(z0, 1.0f), -0.0f, 1e-40f};
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> U(-2.0f, 4.0f);
  std::vector<Cloud> clouds;
  for (int n = 0; n <= 70; ++n) {
    Cloud c;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3f p(U(rng), U(rng), U(rng));
      if (rng() % 3 == 0) p[static_cast<Eigen::Index>(rng() % 3)] = specials[rng() % 8];
      c.push_back(p);
    }
    clouds.push_back(c);
  }
  Cloud big;
  for (int i = 0; i < 20000; ++i) big.emplace_back(U(rng), U(rng), i % 7 == 0 ? specials[rng() % 8] : U(rng));
  clouds.push_back(big);
  for (bool ground_removal : {true, false}) {
    for (double voxel : {0.0, 0.3}) {
      ClusteringConfig cfg;
      cfg.ground_removal = ground_removal;
      cfg.voxel_m = voxel;
      for (const Cloud& c : clouds) {
        Cloud want;
        for (const auto& p : c) {
          if (std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()) && !(ground_removal && p.z() < z0)) {
            want.push_back(p);
          }
        }
        if (voxel > 0.0) want = preprocess(want, cfg, SimdLevel::kBaseline);
        for (SimdLevel level : {SimdLevel::kBaseline, SimdLevel::kAvx2, SimdLevel::kAvx512}) {
          if (simd_clamp(level) != level) continue;
          const Cloud got = preprocess(c, cfg, level);
          ASSERT_EQ(got.size(), want.size()) << simd_name(level) << ", " << c.size() << " points";
          EXPECT_TRUE(got.empty() || std::memcmp(got.data(), want.data(), got.size() * sizeof(Eigen::Vector3f)) == 0)
              << simd_name(level) << ", " << c.size() << " points";
        }
      }
    }
  }
}

// The voxel filter against a slow obvious reference: std::floor of p / voxel
// per axis, std::map from cell to (first index, double sum, count), cells in
// order of their first point. Clouds straddle the origin, and a third of the
// points sit exactly on a cell boundary.
TEST(VoxelFilter, MatchesAStdFloorAndMapReferenceAcrossTheOrigin) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(-3.0, 3.0);
    const double voxel = std::vector<double>{0.2, 0.1, 0.25, 0.3, 1.0}[seed % 5];
    Cloud c;
    for (int i = 0; i < 2000; ++i) {
      Eigen::Vector3f p(static_cast<float>(U(rng)), static_cast<float>(U(rng)), static_cast<float>(U(rng)));
      if (i % 3 == 0) p.x() = static_cast<float>(std::round(p.x() / voxel) * voxel);
      c.push_back(p);
    }
    ClusteringConfig cfg;
    cfg.ground_removal = false;
    cfg.voxel_m = voxel;
    const Cloud got = preprocess(c, cfg);

    struct Acc {
      size_t first;
      Vec3 sum;
      int n;
    };
    std::map<std::array<double, 3>, Acc> cells;
    for (size_t i = 0; i < c.size(); ++i) {
      std::array<double, 3> key{};
      for (int k = 0; k < 3; ++k) key[static_cast<size_t>(k)] = std::floor(static_cast<double>(c[i][k]) * (1.0 / voxel));
      auto it = cells.emplace(key, Acc{i, Vec3::Zero(), 0}).first;
      it->second.sum += c[i].cast<double>();
      ++it->second.n;
    }
    std::vector<Acc> order;
    for (const auto& kv : cells) order.push_back(kv.second);
    std::sort(order.begin(), order.end(), [](const Acc& a, const Acc& b) { return a.first < b.first; });
    ASSERT_EQ(got.size(), order.size()) << "seed " << seed;
    for (size_t v = 0; v < order.size(); ++v) {
      const Eigen::Vector3f want = (order[v].sum / static_cast<double>(order[v].n)).cast<float>();
      ASSERT_EQ(got[v], want) << "seed " << seed << " voxel " << v;
    }
  }
}

TEST_P(ClusteringTest, NonFinitePointsAreRemoved) {
  Cloud c = {Eigen::Vector3f(1, 1, 1), Eigen::Vector3f(NAN, 1, 1), Eigen::Vector3f(1.1f, 1, 1)};
  ClusteringConfig cfg;
  cfg.min_points = 1;
  const auto obs = cluster(c, Vec3::Zero(), cfg, GetParam());
  ASSERT_EQ(obs.size(), 1u);
  EXPECT_EQ(obs[0].points, 2);
}

TEST_P(ClusteringTest, HugeCoordinatesAndTinyCellsStillWork) {
  // |p| / cell beyond the fast grid's range: kFast falls back to PCL, and the
  // voxel filter to a coordinate sort.
  Cloud c = {Eigen::Vector3f(2e7f, 0, 1), Eigen::Vector3f(2e7f, 0.0005f, 1), Eigen::Vector3f(2e7f, 0.5f, 1)};
  const auto parts = euclidean_clusters(c, 0.001, 1, 10, GetParam());
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0], std::vector<int>({0, 1}));
  ClusteringConfig cfg;
  cfg.ground_removal = false;
  cfg.voxel_m = 1e-9;
  const Cloud v = preprocess({Eigen::Vector3f(1e4f, 0, 0), Eigen::Vector3f(1e4f, 0, 0), Eigen::Vector3f(0, 1, 0)}, cfg);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0], Eigen::Vector3f(1e4f, 0, 0));
  EXPECT_EQ(v[1], Eigen::Vector3f(0, 1, 0));
}

INSTANTIATE_TEST_SUITE_P(Backends, ClusteringTest,
                         ::testing::Values(ClusteringBackend::kPcl, ClusteringBackend::kFast),
                         [](const ::testing::TestParamInfo<ClusteringBackend>& i) {
                           return std::string(i.param == ClusteringBackend::kPcl ? "Pcl" : "Fast");
                         });

}  // namespace
}  // namespace apfsim::perception
