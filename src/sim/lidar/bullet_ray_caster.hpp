// Reference ray caster: Bullet's btCollisionWorld::rayTest, one ray at a time.
#pragma once

#include "sim/lidar/ray_caster.hpp"

class btCollisionWorld;
class btCollisionObject;

namespace apfsim::sim {

class BulletRayCaster final : public RayCaster {
 public:
  struct Options {
    // Ray-vs-convex algorithm: Bullet's default is btSubsimplexConvexCast
    // ("approximate but faster"); the GJK convex cast is more accurate on
    // curved primitives. See tests/lidar for the measured errors.
    bool use_gjk_convex_cast = true;
    // Objects the rays pass through (e.g. the vehicle's own body), or nullptr.
    const btCollisionObject* ignore = nullptr;
  };

  // `world` must outlive the caster. Each hit reports the object's user index
  // (BulletStaticGeometry: obstacle index, -1 ground).
  explicit BulletRayCaster(const btCollisionWorld* world);
  BulletRayCaster(const btCollisionWorld* world, const Options& options);

  void cast(const Vec3& origin_W_m, const Mat3& R_WS, const std::vector<Vec3>& dirs_S,
            double range_max_m, RayHits* out) override;
  const char* name() const override { return "bullet"; }

 private:
  const btCollisionWorld* world_;
  Options options_;
};

}  // namespace apfsim::sim
