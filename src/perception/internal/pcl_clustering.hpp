// Internal: the PCL reference back end (the only translation unit that
// includes PCL headers is pcl_clustering.cpp). It is the module
// libapfsim_pcl.so, loaded on first use (pcl_module.cpp, core/module.hpp):
// PCL's libraries cost each process about 80 ms and 40 MB at start-up
// (measured 2026-12-17), and the fast back end is the default.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace apfsim::perception::internal {

// pcl::EuclideanClusterExtraction<pcl::PointXYZ> with a pcl::search::KdTree;
// clusters re-ordered by smallest index. min_points/max_points are >= 0.
// Throws std::runtime_error if the module cannot be loaded (Sensing checks
// perception::backend_available when a scenario asks for this back end).
std::vector<std::vector<int>> pcl_euclidean_clusters(const std::vector<Eigen::Vector3f>& points,
                                                     float tolerance_m, unsigned min_points,
                                                     unsigned max_points);

using PclClusters = std::vector<std::vector<int>> (*)(const std::vector<Eigen::Vector3f>& points, float tolerance_m,
                                                      unsigned min_points, unsigned max_points);
// The module's function (pcl_clustering.cpp), loaded once per process
// (thread-safe); null with *error when it cannot be loaded.
PclClusters pcl_module(std::string* error);
// In the module.
std::vector<std::vector<int>> pcl_clusters_in_module(const std::vector<Eigen::Vector3f>& points,
                                                     float tolerance_m, unsigned min_points,
                                                     unsigned max_points);

}  // namespace apfsim::perception::internal

// The module's one entry point.
extern "C" apfsim::perception::internal::PclClusters apfsim_pcl_clusters_v1();
