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
class btTransform;

namespace apfsim::sim {

// Owns the Bullet shapes and objects for the world's geometry. The objects
// are added to `world` on construction and removed on destruction. Each
// object's user index is its obstacle index (-1 for the ground plane).
//
// Static obstacles and the ground are CF_STATIC_OBJECT objects in the
// StaticFilter group, never paired with each other. Obstacles whose
// motion.moving() are kinematic rigid bodies (mass 0, CF_KINEMATIC_OBJECT,
// never deactivated) in the KinematicFilter group, paired with neither static
// nor kinematic objects (only with the vehicle), and placed at
// pose_at(shape, t) by set_time; at construction they are at t = 0.
class BulletStaticGeometry {
 public:
  BulletStaticGeometry(const WorldGeometry& geometry, btCollisionWorld* world);
  ~BulletStaticGeometry();
  BulletStaticGeometry(const BulletStaticGeometry&) = delete;
  BulletStaticGeometry& operator=(const BulletStaticGeometry&) = delete;

  const std::vector<btCollisionObject*>& objects() const { return raw_objects_; }

  // Moves every moving obstacle to its closed-form pose at t_s (s): the world
  // transform's origin is pose_at(shape, t_s)'s translation (in Bullet's
  // float), the rotation is unchanged; its broadphase AABB is updated. Static
  // objects are not touched (no moving obstacles: nothing to do). Ray tests
  // and contacts after it see the obstacles at t_s.
  void set_time(double t_s);
  bool has_moving() const { return !moving_.empty(); }

  // The floating origin (PhysicsWorld): Bullet's coordinates are the world's
  // minus origin_W_m, so that float keeps its precision far from the world's
  // origin. Re-places every object from its double-precision world pose
  // (moving ones at the time last set, their previous-step pose shifted
  // alike so that their velocity is unchanged). Origin 0 (the default) is the
  // world frame itself.
  void set_origin(const Vec3& origin_W_m);
  const Vec3& origin_W_m() const { return origin_W_m_; }

 private:
  struct MeshData;
  void add_static(std::unique_ptr<btCollisionShape> shape, const Eigen::Isometry3d& X_W, int index);
  void add_moving(std::unique_ptr<btCollisionShape> shape, const Shape& s, int index);
  std::unique_ptr<btCollisionShape> make_shape(const Shape& s);  // keeps a mesh's data in meshes_

  struct Moving {
    btCollisionObject* object = nullptr;
    Shape pose_only;  // X_WS and motion of the obstacle (no mesh): for pose_at
  };
  struct Static {
    btCollisionObject* object = nullptr;
    Eigen::Isometry3d X_W;  // its pose in the world (double)
  };
  std::vector<Moving> moving_;
  std::vector<Static> statics_;
  Vec3 origin_W_m_ = Vec3::Zero();
  double t_s_ = 0.0;  // the time set last
  btCollisionWorld* world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<MeshData>> meshes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  std::vector<btCollisionObject*> raw_objects_;
};

}  // namespace apfsim::sim
