#include "sim/lidar/bullet_ray_caster.hpp"

#include <btBulletCollisionCommon.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Vec3 to_eigen(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

// First t >= 0 where o + t d enters the box |x_k| <= h_k (or the exit point if
// o is inside), kInf if none. Slab method.
double ray_box(const Vec3& o, const Vec3& d, const Vec3& h) {
  double t_in = -kInf, t_out = kInf;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(o[k]) > h[k]) return kInf;
      continue;
    }
    double a = (-h[k] - o[k]) / d[k], b = (h[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t_in = std::max(t_in, a);
    t_out = std::min(t_out, b);
  }
  if (t_in > t_out || t_out < 0.0) return kInf;
  return t_in >= 0.0 ? t_in : t_out;
}

// Quadratic a t^2 + 2 b t + c = 0: roots in increasing order; false if none.
bool roots(double a, double b, double c, double* t0, double* t1) {
  const double disc = b * b - a * c;
  if (disc < 0.0 || a <= 0.0) return false;
  const double s = std::sqrt(disc);
  const double q = b >= 0.0 ? -(b + s) : -(b - s);
  *t0 = q / a;
  *t1 = q != 0.0 ? c / q : *t0;
  if (*t0 > *t1) std::swap(*t0, *t1);
  return true;
}

double first_nonneg(double t0, double t1) { return t0 >= 0.0 ? t0 : (t1 >= 0.0 ? t1 : kInf); }

double ray_sphere(const Vec3& o, const Vec3& d, double r) {
  double t0, t1;
  if (!roots(d.squaredNorm(), o.dot(d), o.squaredNorm() - r * r, &t0, &t1)) return kInf;
  return first_nonneg(t0, t1);
}

// Cylinder about local axis `up` (0, 1, 2) with radius r and half height h.
double ray_cylinder(Vec3 o, Vec3 d, int up, double r, double h) {
  if (up != 2) {  // permute so that the axis is z
    std::swap(o[up], o[2]);
    std::swap(d[up], d[2]);
  }
  double best = kInf;
  double t0, t1;
  if (roots(d.x() * d.x() + d.y() * d.y(), o.x() * d.x() + o.y() * d.y(), o.x() * o.x() + o.y() * o.y() - r * r,
            &t0, &t1)) {
    for (double t : {t0, t1}) {
      if (t >= 0.0 && std::abs(o.z() + t * d.z()) <= h) best = std::min(best, t);
    }
  }
  if (d.z() != 0.0) {
    for (double zc : {-h, h}) {
      const double t = (zc - o.z()) / d.z();
      const Vec3 p = o + t * d;
      if (t >= 0.0 && p.x() * p.x() + p.y() * p.y() <= r * r) best = std::min(best, t);
    }
  }
  return best;
}

// Distance along the unit world ray to `obj`, kInf for a miss, NaN if the
// shape type has no closed form here.
double exact_range(const btCollisionObject* obj, const Vec3& o_W, const Vec3& d_W) {
  const btCollisionShape* shape = obj->getCollisionShape();
  const btTransform& X = obj->getWorldTransform();
  const btMatrix3x3& B = X.getBasis();
  Mat3 R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R(i, j) = B[i][j];
  }
  const Vec3 o = R.transpose() * (o_W - to_eigen(X.getOrigin()));
  const Vec3 d = R.transpose() * d_W;
  switch (shape->getShapeType()) {
    case BOX_SHAPE_PROXYTYPE:
      return ray_box(o, d, to_eigen(static_cast<const btBoxShape*>(shape)->getHalfExtentsWithMargin()));
    case SPHERE_SHAPE_PROXYTYPE:
      return ray_sphere(o, d, static_cast<const btSphereShape*>(shape)->getRadius());
    case CYLINDER_SHAPE_PROXYTYPE: {
      const auto* c = static_cast<const btCylinderShape*>(shape);
      const int up = c->getUpAxis();
      const Vec3 he = to_eigen(c->getHalfExtentsWithMargin());
      return ray_cylinder(o, d, up, he[(up + 1) % 3], he[up]);
    }
    case STATIC_PLANE_PROXYTYPE: {
      const auto* p = static_cast<const btStaticPlaneShape*>(shape);
      const Vec3 n = to_eigen(p->getPlaneNormal());
      const double dn = n.dot(d);
      if (dn == 0.0) return kInf;
      const double t = (p->getPlaneConstant() - n.dot(o)) / dn;
      return t >= 0.0 ? t : kInf;
    }
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

// ClosestRayResultCallback whose broadphase filter hook also runs the exact
// narrowphase (and then tells Bullet to skip its own).
struct Callback : btCollisionWorld::ClosestRayResultCallback {
  Callback(const btVector3& from, const btVector3& to, const BulletRayCaster::Options& opt, const Vec3& o_W,
           const Vec3& d_W, double length)
      : ClosestRayResultCallback(from, to), self(this), options(opt), o_W(o_W), d_W(d_W), length(length) {}

  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (options.ignore != nullptr && obj == options.ignore) return false;
    if (!ClosestRayResultCallback::needsCollision(proxy)) return false;
    if (options.narrowphase == BulletRayCaster::Narrowphase::kBullet) return true;
    const double t = exact_range(obj, o_W, d_W);
    if (std::isnan(t)) return true;  // Bullet's own ray test for this shape
    const double fraction = t / length;
    if (fraction <= 1.0 && fraction < static_cast<double>(self->m_closestHitFraction)) {
      self->m_closestHitFraction = static_cast<btScalar>(fraction);
      self->m_collisionObject = obj;
      self->exact_fraction = fraction;
    }
    return false;
  }

  Callback* self;  // needsCollision is const in Bullet's interface
  const BulletRayCaster::Options& options;
  Vec3 o_W, d_W;
  double length;
  double exact_fraction = -1.0;  // full-precision fraction of an exact hit
};

}  // namespace

BulletRayCaster::BulletRayCaster(const btCollisionWorld* world) : BulletRayCaster(world, Options()) {}

BulletRayCaster::BulletRayCaster(const btCollisionWorld* world, const Options& options)
    : world_(world), options_(options) {}

void BulletRayCaster::cast(const Vec3& origin_world_m, const Mat3& R_WS, const std::vector<Vec3>& dirs_S,
                           double range_max_m, RayHits* out) {
  // In the Bullet world's own frame (PhysicsWorld's floating origin).
  const Vec3 origin_W_m = options_.frame_origin_W_m == nullptr || options_.frame_origin_W_m->isZero(0.0)
                              ? origin_world_m
                              : Vec3(origin_world_m - *options_.frame_origin_W_m);
  const size_t n = dirs_S.size();
  out->range_m.assign(n, std::numeric_limits<float>::infinity());
  out->object.assign(n, kNoHit);
  const unsigned flags = options_.use_gjk_convex_cast ? btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest
                                                      : btTriangleRaycastCallback::kF_UseSubSimplexConvexCastRaytest;
  const btVector3 from(static_cast<btScalar>(origin_W_m.x()), static_cast<btScalar>(origin_W_m.y()),
                       static_cast<btScalar>(origin_W_m.z()));
  for (size_t i = 0; i < n; ++i) {
    const Vec3 d_W = R_WS * dirs_S[i];
    const Vec3 to_W = origin_W_m + range_max_m * d_W;
    const btVector3 to(static_cast<btScalar>(to_W.x()), static_cast<btScalar>(to_W.y()),
                       static_cast<btScalar>(to_W.z()));
    Callback cb(from, to, options_, origin_W_m, d_W, range_max_m);
    cb.m_flags = flags;
    world_->rayTest(from, to, cb);
    if (!cb.hasHit()) continue;
    // An exact hit that no Bullet-tested object beat keeps its double fraction.
    const bool exact = cb.exact_fraction >= 0.0 &&
                       static_cast<btScalar>(cb.exact_fraction) == cb.m_closestHitFraction;
    const double fraction = exact ? cb.exact_fraction : static_cast<double>(cb.m_closestHitFraction);
    out->range_m[i] = static_cast<float>(fraction * range_max_m);
    out->object[i] = cb.m_collisionObject->getUserIndex();
  }
}

}  // namespace apfsim::sim
