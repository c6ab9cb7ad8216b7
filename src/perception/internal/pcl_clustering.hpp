// Internal: the PCL reference back end (the only translation unit that
// includes PCL headers is pcl_clustering.cpp).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace apfsim::perception::internal {

// pcl::EuclideanClusterExtraction<pcl::PointXYZ> with a pcl::search::KdTree;
// clusters re-ordered by smallest index. min_points/max_points are >= 0.
std::vector<std::vector<int>> pcl_euclidean_clusters(const std::vector<Eigen::Vector3f>& points,
                                                     float tolerance_m, unsigned min_points,
                                                     unsigned max_points);

}  // namespace apfsim::perception::internal
