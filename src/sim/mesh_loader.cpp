#include "sim/mesh_loader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <fstream>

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

}  // namespace

Status load_mesh(const std::string& path, double scale, TriangleMesh* out) {
  out->vertices_m.clear();
  out->triangles.clear();
  if (!(std::isfinite(scale) && scale > 0.0)) {
    return Status::Error(Status::Code::kInvalidInput, "scale must be a positive finite number");
  }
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

}  // namespace apfsim::sim
