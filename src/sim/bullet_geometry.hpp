// Builds Bullet collision objects from plain WorldGeometry (the obstacles and
// the ground plane). Used by the physics world and by the LiDAR's Bullet
// ray-cast back end, so both see exactly the same geometry.
#pragma once

#include "core/geometry.hpp"

#include <memory>
#include <vector>

class btCollisionWorld;
class btCollisionObject;
class btCollisionShape;
class btTriangleIndexVertexArray;

namespace apfsim::sim {

// Owns the Bullet shapes and objects for the static world. The objects are
// added to `world` on construction and removed on destruction. Each object's
// user index is its obstacle index (-1 for the ground plane).
class BulletStaticGeometry {
 public:
  BulletStaticGeometry(const WorldGeometry& geometry, btCollisionWorld* world);
  ~BulletStaticGeometry();
  BulletStaticGeometry(const BulletStaticGeometry&) = delete;
  BulletStaticGeometry& operator=(const BulletStaticGeometry&) = delete;

  const std::vector<btCollisionObject*>& objects() const { return raw_objects_; }

 private:
  struct MeshData;
  btCollisionWorld* world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<MeshData>> meshes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  std::vector<btCollisionObject*> raw_objects_;
};

}  // namespace apfsim::sim
