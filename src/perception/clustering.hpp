// Obstacle extraction from a LiDAR point cloud (paper Sec. III-D): ground
// removal, optional voxel filter, Euclidean clustering, per-cluster centroid
// C_i, nearest point, size and AABB. No PCL types in this header.
#pragma once

#include "core/geometry.hpp"
#include "core/simd.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace apfsim::perception {

struct ClusteringConfig {
  // Points with z below this height above the ground plane z = 0 are removed.
  double ground_height_m = 0.3;
  bool ground_removal = true;
  // Voxel filter leaf size, 0 = off. Each occupied cell floor(p / voxel_m)
  // (grid anchored at the world origin) is replaced by the centroid of its
  // points; output cells in order of their first point in the input.
  double voxel_m = 0.0;
  // Two points are neighbours iff their squared distance, computed in float
  // as ((dx*dx + dy*dy) + dz*dz), is strictly below float(tol_f * tol_f) with
  // tol_f = float(tolerance_m) -- exactly PCL's EuclideanClusterExtraction /
  // KdTreeFLANN::radiusSearch test. Clusters are the connected components.
  double tolerance_m = 1.0;
  // Components with fewer than min_points or more than max_points points are
  // dropped (not split), as PCL does.
  int min_points = 5;
  int max_points = 1000000;
};

enum class ClusteringBackend {
  kPcl,   // pcl::EuclideanClusterExtraction + pcl::search::KdTree (reference)
  kFast,  // sorted voxel grid + union-find over cells (identical partition)
};

// Ground removal, non-finite point removal and the voxel filter (shared by
// both back ends, so they cluster the same cloud).
// `level`: the vector level of the point filter (core/simd.hpp; every level
// keeps the same points, bit for bit).
std::vector<Eigen::Vector3f> preprocess(const std::vector<Eigen::Vector3f>& points_W,
                                        const ClusteringConfig& config, SimdLevel level = simd_default());

// True if `backend` can run in this process; false with *error if not (the
// PCL back end is a module loaded on first use: internal/pcl_clustering.hpp).
bool backend_available(ClusteringBackend backend, std::string* error);

// Euclidean clustering of `points` (no preprocessing). Each cluster lists its
// point indices in increasing order; clusters are ordered by their smallest
// index. tolerance_m <= 0 or NaN gives no clusters.
std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector3f>& points,
                                                 double tolerance_m, int min_points, int max_points,
                                                 ClusteringBackend backend = ClusteringBackend::kFast);

// Centroid (mean, accumulated in double), the point nearest to sensor_W_m
// (first on ties), point count and AABB of points[indices].
PerceivedObstacle summarize(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                            const Vec3& sensor_W_m);

// preprocess + euclidean_clusters + summarize.
std::vector<PerceivedObstacle> cluster(const std::vector<Eigen::Vector3f>& points_W, const Vec3& sensor_W_m,
                                       const ClusteringConfig& config,
                                       ClusteringBackend backend = ClusteringBackend::kFast);

}  // namespace apfsim::perception
