// Reference ray caster: Bullet's btCollisionWorld::rayTest, one ray at a time,
// with a ClosestRayResultCallback.
#pragma once

#include "sim/lidar/ray_caster.hpp"

class btCollisionWorld;
class btCollisionObject;

namespace apfsim::sim {

class BulletRayCaster final : public RayCaster {
 public:
  // How the ray meets each candidate object that Bullet's broadphase finds.
  enum class Narrowphase {
    // Bullet's own per-object ray test. For convex shapes this is an
    // iterative convex cast (btSubsimplexConvexCast by default, "approximate"
    // per Bullet's docs): on BulletStaticGeometry's margin-0 primitives and
    // its 1 km ground box it is off by 1-10 cm on curved/grazing hits and by
    // up to metres on the ground at grazing angles (see tests/lidar).
    kBullet,
    // Closed-form ray tests, in double, on the Bullet shapes' own parameters
    // (btBoxShape half extents, btSphereShape radius, btCylinderShape radius
    // and half height, btStaticPlaneShape) and world transforms; every other
    // shape (btBvhTriangleMeshShape: Bullet's exact triangle ray test) goes to
    // Bullet's ray test. Broadphase, filtering and the closest-hit logic stay
    // Bullet's.
    kExact,
  };

  struct Options {
    Narrowphase narrowphase = Narrowphase::kExact;
    // kBullet only: use btGjkConvexCast instead of btSubsimplexConvexCast
    // (it misses margin-0 boxes entirely).
    bool use_gjk_convex_cast = false;
    // Objects the rays pass through (e.g. the vehicle's own body), or nullptr.
    const btCollisionObject* ignore = nullptr;
    // The world's frame in `world` (PhysicsWorld::origin_W_m, which moves):
    // rays are cast from origin_W_m - *frame_origin_W_m. nullptr: the world frame.
    const Vec3* frame_origin_W_m = nullptr;
  };

  // `world` must outlive the caster. Each hit reports the object's user index
  // (BulletStaticGeometry: obstacle index, -1 ground).
  //
  // The caster does not own `world` and never moves its objects: moving
  // obstacles are wherever the world's owner last placed them, i.e. at
  // PhysicsWorld::time_s() after PhysicsWorld::step, or at t after
  // BulletStaticGeometry::set_time(t) on a world built for ray casting only.
  explicit BulletRayCaster(const btCollisionWorld* world);
  BulletRayCaster(const btCollisionWorld* world, const Options& options);

  // A no-op: the world's owner places the moving obstacles (see above).
  void set_time(double /*t_s*/) override {}

  void cast(const Vec3& origin_W_m, const Mat3& R_WS, const std::vector<Vec3>& dirs_S,
            double range_max_m, RayHits* out) override;
  const char* name() const override { return "bullet"; }

 private:
  const btCollisionWorld* world_;
  Options options_;
};

}  // namespace apfsim::sim
