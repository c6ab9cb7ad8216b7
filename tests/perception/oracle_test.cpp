// Oracle: the fast clustering must produce exactly PCL's partition.
#include "perception/clustering.hpp"
#include "sim/lidar/embree_ray_caster.hpp"
#include "sim/lidar/lidar.hpp"
#include "../lidar/test_worlds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>

namespace apfsim::perception {
namespace {

using Cloud = std::vector<Eigen::Vector3f>;

struct Stats {
  int cases = 0, identical = 0;
  long clusters = 0, points = 0;
};
Stats g_stats;  // per test (reset by the fixture)

class ClusteringOracle : public ::testing::Test {
 protected:
  void SetUp() override { g_stats = Stats(); }
  void TearDown() override {
    if (g_stats.cases == 0) return;
    std::printf("oracle: %d/%d cases identical (%ld clusters, %ld points in total)\n", g_stats.identical,
                g_stats.cases, g_stats.clusters, g_stats.points);
  }
};

void expect_same_partition(const Cloud& c, double tol, int min_p, int max_p, const std::string& what) {
  const auto ref = euclidean_clusters(c, tol, min_p, max_p, ClusteringBackend::kPcl);
  const auto fast = euclidean_clusters(c, tol, min_p, max_p, ClusteringBackend::kFast);
  ++g_stats.cases;
  g_stats.clusters += static_cast<long>(ref.size());
  g_stats.points += static_cast<long>(c.size());
  if (ref == fast) {
    ++g_stats.identical;
    return;
  }
  ADD_FAILURE() << what << ": n=" << c.size() << " tol=" << tol << " min=" << min_p << " max=" << max_p
                << " pcl clusters=" << ref.size() << " fast clusters=" << fast.size();
}

Cloud uniform(std::mt19937_64* rng, int n, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Cloud c;
  for (int i = 0; i < n; ++i) {
    c.emplace_back((lo + (hi - lo).cwiseProduct(Vec3(U(*rng), U(*rng), U(*rng)))).cast<float>());
  }
  return c;
}

TEST_F(ClusteringOracle, SeededUniformCloudsNearPercolation) {
  // Mean neighbour count n * 4/3 pi tol^3 / V around the 3D percolation
  // threshold (~2.7) gives many clusters of all sizes.
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const int n = 100 + static_cast<int>(U(rng) * 6000);
    const double tol = 0.05 + 2.0 * U(rng);
    const double degree = 0.5 + 5.0 * U(rng);
    const double side = std::cbrt(n * 4.0 / 3.0 * kPi * tol * tol * tol / degree);
    const Vec3 offset = U(rng) < 0.3 ? Vec3(1000.0 * U(rng), -500.0, 30.0) : Vec3::Zero();  // large coordinates
    const Cloud c = uniform(&rng, n, offset, offset + Vec3::Constant(side));
    const int min_p = std::vector<int>{1, 2, 5, 20}[seed % 4];
    const int max_p = std::vector<int>{1000000, 50, 200}[seed % 3];
    expect_same_partition(c, tol, min_p, max_p, "uniform seed " + std::to_string(seed));
  }
}

TEST_F(ClusteringOracle, SeededBlobsFlatAndThinClouds) {
  for (std::uint64_t seed = 100; seed < 125; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::normal_distribution<double> N(0.0, 1.0);
    Cloud c;
    const int blobs = 2 + static_cast<int>(U(rng) * 20);
    for (int b = 0; b < blobs; ++b) {
      const Vec3 centre(60 * U(rng) - 30, 60 * U(rng) - 30, 5 * U(rng));
      const Vec3 sigma(0.05 + 2 * U(rng), 0.05 + 2 * U(rng), U(rng) < 0.3 ? 0.0 : 0.05 + U(rng));  // some flat
      const int m = 5 + static_cast<int>(U(rng) * 800);
      for (int i = 0; i < m; ++i) {
        c.emplace_back((centre + Vec3(sigma.x() * N(rng), sigma.y() * N(rng), sigma.z() * N(rng))).cast<float>());
      }
    }
    const Cloud noise = uniform(&rng, 50 + static_cast<int>(U(rng) * 500), Vec3(-35, -35, 0), Vec3(35, 35, 6));
    c.insert(c.end(), noise.begin(), noise.end());
    std::shuffle(c.begin(), c.end(), rng);
    // A few exact duplicates.
    for (int i = 0; i < 10; ++i) c.push_back(c[static_cast<size_t>(U(rng) * static_cast<double>(c.size() - 1))]);
    for (double tol : {0.1, 0.35, 1.0, 2.5}) expect_same_partition(c, tol, 3, 1000000, "blobs seed " + std::to_string(seed));
  }
}

TEST_F(ClusteringOracle, LatticeCloudsWithDistanceTies) {
  // Points on lattices whose spacing equals the tolerance: many pairs sit
  // exactly on (or within a rounding of) the threshold.
  for (std::uint64_t seed = 200; seed < 230; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const double spacing = std::vector<double>{0.5, 0.1, 0.2, 1.0, 0.3}[seed % 5];
    const double fill = 0.3 + 0.6 * U(rng);
    Cloud c;
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) {
        for (int k = 0; k < 8; ++k) {
          if (U(rng) < fill) {
            c.emplace_back(static_cast<float>(i * spacing), static_cast<float>(j * spacing),
                           static_cast<float>(k * spacing));
          }
        }
      }
    }
    for (double f : {1.0, std::sqrt(2.0), std::sqrt(3.0), 1.0000001, 0.9999999}) {
      expect_same_partition(c, spacing * f, 1, 1000000, "lattice seed " + std::to_string(seed));
    }
  }
}

TEST_F(ClusteringOracle, LatticesAcrossTheOriginWithPointsOnCellBoundaries) {
  // Lattices from -10 to +9 spacings on each axis, spacing a multiple of the
  // fast grid's cell or of the tolerance, so that many points sit exactly on
  // (or a rounding from) cell boundaries on both sides of zero, where the
  // cell index is floor(p / cell) of a negative number.
  for (std::uint64_t seed = 300; seed < 320; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const double tol = std::vector<double>{1.0, 0.5, 0.3, 0.25}[seed % 4];
    const double cell = tol / std::sqrt(3.0) * (1.0 - 1e-4);
    const double spacing = seed % 2 == 0 ? cell : 0.5 * tol;
    const double fill = 0.1 + 0.2 * U(rng);  // below percolation: many components
    Cloud c;
    for (int i = -10; i < 10; ++i) {
      for (int j = -10; j < 10; ++j) {
        for (int k = -4; k < 4; ++k) {
          if (U(rng) < fill) {
            c.emplace_back(static_cast<float>(i * spacing), static_cast<float>(j * spacing),
                           static_cast<float>(k * spacing));
          }
        }
      }
    }
    expect_same_partition(c, tol, 1, 1000000, "lattice across the origin, seed " + std::to_string(seed));
  }
}

// Blobs 580 km apart in x and y, at heights 0, 34.6 km and 52 km: the
// fast grid's keys take 57 bits, and the two upper layers' keys differ in
// their top byte the other way round from their lower seven (a radix sort
// that stopped a byte short would interleave them and the cell walk would
// miss neighbours). The partition is still PCL's.
TEST_F(ClusteringOracle, GridsWhoseKeysFillEightBytes) {
  std::mt19937_64 rng(62);
  std::normal_distribution<double> N(0.0, 0.8);
  for (int trial = 0; trial < 4; ++trial) {
    Cloud c;
    for (double z : {0.0, 3.46e4, 5.2e4}) {
      for (int corner = 0; corner < 4; ++corner) {
        const Vec3 centre((corner & 1) ? 2.9e5 : -2.9e5, (corner & 2) ? 2.9e5 : -2.9e5, z);
        for (int i = 0; i < 40 + 10 * trial; ++i) c.emplace_back((centre + Vec3(N(rng), N(rng), N(rng))).cast<float>());
      }
    }
    std::shuffle(c.begin(), c.end(), rng);
    expect_same_partition(c, 1.0, 1, 1000000, "eight-byte keys, trial " + std::to_string(trial));
    expect_same_partition(c, 0.7, 3, 1000000, "eight-byte keys, tol 0.7, trial " + std::to_string(trial));
  }
}

TEST_F(ClusteringOracle, SimulatedLidarScans) {
  const WorldGeometry g = testing::mixed_world(11);
  auto lidar = sim::Lidar(sim::LidarConfig{}, std::make_shared<sim::EmbreeRayCaster>(g));
  const std::vector<Vec3> positions = {Vec3(0, 0, 2), Vec3(5, -3, 1.5), Vec3(-12, 10, 4), Vec3(20, 5, 1)};
  std::mt19937_64 rng(9);
  for (size_t k = 0; k < positions.size(); ++k) {
    const Mat3 R = testing::pose(positions[k], 0.3 * static_cast<double>(k), 0.05, -0.03).linear();
    const sim::LidarScan s = lidar.scan(positions[k], R);
    for (double voxel : {0.0, 0.2}) {
      ClusteringConfig cfg;
      cfg.voxel_m = voxel;
      const Cloud pts = preprocess(s.points_W_m, cfg);
      for (double tol : {0.3, 0.5, 1.0, 2.0}) {
        expect_same_partition(pts, tol, cfg.min_points, cfg.max_points,
                              "scan " + std::to_string(k) + " voxel " + std::to_string(voxel));
      }
      // The same scan without ground removal (the ground makes huge clusters).
      ClusteringConfig raw = cfg;
      raw.ground_removal = false;
      expect_same_partition(preprocess(s.points_W_m, raw), 0.5, 5, 1000000, "scan with ground");
    }
  }
}

TEST_F(ClusteringOracle, ClusterSummariesAgree) {
  const WorldGeometry g = testing::mixed_world(3);
  auto lidar = sim::Lidar(sim::LidarConfig{}, std::make_shared<sim::EmbreeRayCaster>(g));
  const sim::LidarScan s = lidar.scan(Vec3(1, 1, 2), Mat3::Identity());
  const auto a = cluster(s.points_W_m, s.origin_W_m, ClusteringConfig{}, ClusteringBackend::kPcl);
  const auto b = cluster(s.points_W_m, s.origin_W_m, ClusteringConfig{}, ClusteringBackend::kFast);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 10u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].points, b[i].points);
    EXPECT_EQ(a[i].centroid_W_m, b[i].centroid_W_m);
    EXPECT_EQ(a[i].nearest_W_m, b[i].nearest_W_m);
  }
}

}  // namespace
}  // namespace apfsim::perception
