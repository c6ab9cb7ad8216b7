// The PCL reference back end, built as the module libapfsim_pcl.so
// (internal/pcl_clustering.hpp).
#include "perception/internal/pcl_clustering.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>

namespace apfsim::perception::internal {

std::vector<std::vector<int>> pcl_clusters_in_module(const std::vector<Eigen::Vector3f>& points,
                                                     float tolerance_m, unsigned min_points,
                                                     unsigned max_points) {
  std::vector<std::vector<int>> out;
  if (points.empty()) return out;
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    (*cloud)[i].x = points[i].x();
    (*cloud)[i].y = points[i].y();
    (*cloud)[i].z = points[i].z();
  }
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance_m);
  ec.setMinClusterSize(static_cast<pcl::uindex_t>(min_points));
  ec.setMaxClusterSize(static_cast<pcl::uindex_t>(max_points));
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  out.reserve(clusters.size());
  for (const auto& c : clusters) {
    std::vector<int> idx(c.indices.begin(), c.indices.end());
    std::sort(idx.begin(), idx.end());
    out.push_back(std::move(idx));
  }
  std::sort(out.begin(), out.end(), [](const std::vector<int>& a, const std::vector<int>& b) {
    return a.front() < b.front();
  });
  return out;
}

}  // namespace apfsim::perception::internal

extern "C" __attribute__((visibility("default"))) apfsim::perception::internal::PclClusters apfsim_pcl_clusters_v1() {
  return &apfsim::perception::internal::pcl_clusters_in_module;
}
