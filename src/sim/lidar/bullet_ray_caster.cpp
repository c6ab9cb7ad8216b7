#include "sim/lidar/bullet_ray_caster.hpp"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

#include <limits>

namespace apfsim::sim {

namespace {

struct ClosestIgnoring : btCollisionWorld::ClosestRayResultCallback {
  ClosestIgnoring(const btVector3& from, const btVector3& to, const btCollisionObject* ignore)
      : ClosestRayResultCallback(from, to), ignore_(ignore) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (ignore_ != nullptr && proxy->m_clientObject == ignore_) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }
  const btCollisionObject* ignore_;
};

}  // namespace

BulletRayCaster::BulletRayCaster(const btCollisionWorld* world) : BulletRayCaster(world, Options()) {}

BulletRayCaster::BulletRayCaster(const btCollisionWorld* world, const Options& options)
    : world_(world), options_(options) {}

void BulletRayCaster::cast(const Vec3& origin_W_m, const Mat3& R_WS, const std::vector<Vec3>& dirs_S,
                           double range_max_m, RayHits* out) {
  const size_t n = dirs_S.size();
  out->range_m.assign(n, std::numeric_limits<float>::infinity());
  out->object.assign(n, kNoHit);
  const btVector3 from(static_cast<btScalar>(origin_W_m.x()), static_cast<btScalar>(origin_W_m.y()),
                       static_cast<btScalar>(origin_W_m.z()));
  for (size_t i = 0; i < n; ++i) {
    const Vec3 to_W = origin_W_m + range_max_m * (R_WS * dirs_S[i]);
    const btVector3 to(static_cast<btScalar>(to_W.x()), static_cast<btScalar>(to_W.y()),
                       static_cast<btScalar>(to_W.z()));
    ClosestIgnoring cb(from, to, options_.ignore);
    cb.m_flags = options_.use_gjk_convex_cast ? btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest
                                              : btTriangleRaycastCallback::kF_UseSubSimplexConvexCastRaytest;
    world_->rayTest(from, to, cb);
    if (cb.hasHit()) {
      out->range_m[i] = static_cast<float>(static_cast<double>(cb.m_closestHitFraction) * range_max_m);
      out->object[i] = cb.m_collisionObject->getUserIndex();
    }
  }
}

}  // namespace apfsim::sim
