// Loads any mesh format assimp reads into a plain TriangleMesh (triangulated,
// all sub-meshes and node transforms flattened, scaled uniformly).
#pragma once

#include "core/geometry.hpp"

#include <string>

namespace apfsim::sim {

// On failure returns a Status whose message says what is wrong with `path`
// (missing, unreadable, not a mesh, no triangles).
Status load_mesh(const std::string& path, double scale, TriangleMesh* out);

}  // namespace apfsim::sim
