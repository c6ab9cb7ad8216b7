// Loading the PCL module (internal/pcl_clustering.hpp).
#include "perception/internal/pcl_clustering.hpp"

#include "core/module.hpp"

#include <mutex>
#include <stdexcept>

#ifndef APFSIM_PCL_MODULE_BUILD_PATH
#error "APFSIM_PCL_MODULE_BUILD_PATH: the module's path in the build tree (src/perception/CMakeLists.txt)"
#endif

namespace apfsim::perception::internal {

PclClusters pcl_module(std::string* error) {
  static std::once_flag once;
  static PclClusters f = nullptr;
  static std::string load_error;
  std::call_once(once, [] {
    using Entry = PclClusters (*)();
    std::string e;
    auto entry = reinterpret_cast<Entry>(core::open_module_entry(
        "libapfsim_pcl.so", APFSIM_PCL_MODULE_BUILD_PATH, "APFSIM_PCL_MODULE",
        reinterpret_cast<const void*>(&pcl_module), "apfsim_pcl_clusters_v1", &e));
    f = entry ? entry() : nullptr;
    if (!f) load_error = "perception: the PCL back end: " + e;
  });
  if (!f && error) *error = load_error;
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
