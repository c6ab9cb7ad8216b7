#include "sim/mesh_loader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <tuple>

namespace apfsim::sim {

namespace {

void append_node(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, double scale,
                 TriangleMesh* out) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const int base = static_cast<int>(out->vertices_m.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      aiVector3D p = X * mesh->mVertices[v];
      out->vertices_m.emplace_back(static_cast<float>(p.x * scale), static_cast<float>(p.y * scale),
                                   static_cast<float>(p.z * scale));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      out->triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                  base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) append_node(scene, node->mChildren[c], X, scale, out);
}

// One read through assimp (what load_mesh does without its cache).
Status parse_mesh(const std::string& path, double scale, TriangleMesh* out) {
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) return Status::Error(Status::Code::kInvalidInput, "mesh file not found or unreadable: " + path);
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    return Status::Error(Status::Code::kInvalidInput,
                         "not a mesh assimp can read: " + path + " (" + importer.GetErrorString() + ")");
  }
  append_node(scene, scene->mRootNode, aiMatrix4x4(), scale, out);
  if (out->triangles.empty()) {
    return Status::Error(Status::Code::kInvalidInput, "mesh has no triangles: " + path);
  }
  for (const auto& v : out->vertices_m) {
    if (!v.allFinite()) return Status::Error(Status::Code::kInvalidInput, "mesh has non-finite vertices: " + path);
  }
  return Status::Ok();
}

// Meshes already read in this process, by (path, scale), each with the
// file's size and modification time when it was read. A run reads its
// vehicle's mesh at least twice (the scenario's check, the world) and every
// run of a batch reads the same files: assimp's OBJ reader alone fills a
// 16 MB buffer at each read.
struct CacheKey {
  std::string path;
  std::uint64_t scale_bits;
  bool operator<(const CacheKey& o) const { return std::tie(path, scale_bits) < std::tie(o.path, o.scale_bits); }
};
struct CacheEntry {
  std::uintmax_t size = 0;
  std::filesystem::file_time_type mtime;
  TriangleMesh mesh;
};
constexpr size_t kCacheEntries = 64;  // beyond this the cache starts again

struct MeshCache {
  std::mutex mu;
  std::map<CacheKey, CacheEntry> entries;
  MeshCacheStats stats;
};
MeshCache& cache() {
  static MeshCache c;
  return c;
}

// The file's size and time, or false if either cannot be read.
bool file_stamp(const std::string& path, std::uintmax_t* size, std::filesystem::file_time_type* mtime) {
  std::error_code e1, e2;
  *size = std::filesystem::file_size(path, e1);
  *mtime = std::filesystem::last_write_time(path, e2);
  return !e1 && !e2;
}

}  // namespace

MeshCacheStats mesh_cache_stats() {
  std::lock_guard<std::mutex> l(cache().mu);
  return cache().stats;
}

Status load_mesh(const std::string& path, double scale, TriangleMesh* out) {
  out->vertices_m.clear();
  out->triangles.clear();
  if (!(std::isfinite(scale) && scale > 0.0)) {
    return Status::Error(Status::Code::kInvalidInput, "scale must be a positive finite number");
  }
  CacheKey key{path, 0};
  std::memcpy(&key.scale_bits, &scale, sizeof scale);
  std::uintmax_t size = 0;
  std::filesystem::file_time_type mtime;
  const bool stamped = file_stamp(path, &size, &mtime);
  MeshCache& c = cache();
  if (stamped) {
    std::lock_guard<std::mutex> l(c.mu);
    const auto it = c.entries.find(key);
    if (it != c.entries.end() && it->second.size == size && it->second.mtime == mtime) {
      *out = it->second.mesh;
      ++c.stats.hits;
      return Status::Ok();
    }
  }
  Status s = parse_mesh(path, scale, out);
  std::lock_guard<std::mutex> l(c.mu);
  ++c.stats.parses;
  if (s.ok() && stamped) {
    if (c.entries.size() >= kCacheEntries) c.entries.clear();
    c.entries[key] = CacheEntry{size, mtime, *out};
  }
  return s;
}

}  // namespace apfsim::sim
