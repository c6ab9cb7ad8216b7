// Point Cloud Data (PCD v0.7) reader for what pcd_writer.hpp writes:
// FIELDS x y z, SIZE 4 4 4, TYPE F F F, DATA ascii or binary, unorganized
// or organized (WIDTH x HEIGHT = POINTS). Other layouts are refused with a
// message naming the header line.
#pragma once

#include "core/types.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace apfsim::sim {

Status read_pcd(const std::string& path, std::vector<Eigen::Vector3f>* points);

}  // namespace apfsim::sim
