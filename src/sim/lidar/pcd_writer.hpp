// Point Cloud Data (PCD v0.7) writer, FIELDS x y z (float32), no PCL needed.
// The files open in pcl_viewer, CloudCompare and pcl::io::loadPCDFile.
#pragma once

#include "core/types.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace apfsim::sim {

enum class PcdFormat { kAscii, kBinary };

// Writes an unorganized cloud (WIDTH = size, HEIGHT = 1, VIEWPOINT identity).
// Returns a non-ok Status if the file cannot be written.
Status write_pcd(const std::string& path, const std::vector<Eigen::Vector3f>& points,
                 PcdFormat format = PcdFormat::kBinary);

}  // namespace apfsim::sim
