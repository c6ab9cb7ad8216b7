// Loading the PCL module (internal/pcl_clustering.hpp).
#include "perception/internal/pcl_clustering.hpp"

#include "core/module.hpp"

#include <stdexcept>

#ifndef APFSIM_PCL_MODULE_BUILD_PATH
#error "APFSIM_PCL_MODULE_BUILD_PATH: the module's path in the build tree (src/perception/CMakeLists.txt)"
#endif

namespace apfsim::perception::internal {

PclClusters pcl_module(std::string* error) {
  static core::LazyModule module("libapfsim_pcl.so", APFSIM_PCL_MODULE_BUILD_PATH, "APFSIM_PCL_MODULE",
                                 "apfsim_pcl_clusters_v1");
  std::string e;
  using Entry = PclClusters (*)();
  const auto entry = reinterpret_cast<Entry>(module.entry(reinterpret_cast<const void*>(&pcl_module), &e));
  const PclClusters f = entry ? entry() : nullptr;
  if (!f && error) *error = "perception: the PCL back end: " + e;
  return f;
}

std::vector<std::vector<int>> pcl_euclidean_clusters(const std::vector<Eigen::Vector3f>& points, float tolerance_m,
                                                     unsigned min_points, unsigned max_points) {
  std::string e;
  const PclClusters f = pcl_module(&e);
  if (!f) throw std::runtime_error(e);
  return f(points, tolerance_m, min_points, max_points);
}

}  // namespace apfsim::perception::internal
