// Loads any mesh format assimp reads into a plain TriangleMesh (triangulated,
// all sub-meshes and node transforms flattened, scaled uniformly).
#pragma once

#include "core/geometry.hpp"

#include <string>

namespace apfsim::sim {

// On failure returns a Status whose message says what is wrong with `path`
// (missing, unreadable, not a mesh, no triangles).
//
// A file read before in this process (same path and scale, and the same
// size and modification time as then) is not parsed again: *out is a copy
// of what the first read gave. Thread-safe.
Status load_mesh(const std::string& path, double scale, TriangleMesh* out);

struct MeshCacheStats {
  long parses = 0;  // files handed to assimp
  long hits = 0;    // loads served from the cache
};
MeshCacheStats mesh_cache_stats();

}  // namespace apfsim::sim
