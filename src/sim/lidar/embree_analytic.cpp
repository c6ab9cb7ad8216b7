#include "sim/lidar/embree_analytic.hpp"

#include <cmath>
#include <utility>
#include <vector>

namespace apfsim::sim::embree_analytic {

namespace {

// Smallest root of the ray-shape equation in (tnear, tfar), or -1 if none.
// `n_S` receives the outward normal in the shape frame.
double intersect_shape(const Analytic& a, const Vec3& o_S, const Vec3& d_S, double tnear, double tfar,
                       Vec3* n_S) {
  double best = -1.0;
  auto consider = [&](double t, const Vec3& n) {
    if (t >= tnear && t <= tfar && (best < 0.0 || t < best)) {
      best = t;
      *n_S = n;
    }
  };
  if (!a.cylinder) {
    const double qa = d_S.squaredNorm();
    const double qb = o_S.dot(d_S);
    const double qc = o_S.squaredNorm() - a.radius * a.radius;
    const double disc = qb * qb - qa * qc;
    if (disc < 0.0 || qa <= 0.0) return -1.0;
    const double s = std::sqrt(disc);
    // Numerically stable pair of roots.
    const double q = qb >= 0.0 ? -(qb + s) : -(qb - s);
    double t0 = q / qa;
    double t1 = q != 0.0 ? qc / q : t0;
    if (t0 > t1) std::swap(t0, t1);
    consider(t0, o_S + t0 * d_S);
    if (best < 0.0) consider(t1, o_S + t1 * d_S);
    return best;
  }
  const double h = a.half_height;
  const double r2 = a.radius * a.radius;
  // Side: x^2 + y^2 = r^2 with |z| <= h.
  const double qa = d_S.x() * d_S.x() + d_S.y() * d_S.y();
  if (qa > 0.0) {
    const double qb = o_S.x() * d_S.x() + o_S.y() * d_S.y();
    const double qc = o_S.x() * o_S.x() + o_S.y() * o_S.y() - r2;
    const double disc = qb * qb - qa * qc;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      const double q = qb >= 0.0 ? -(qb + s) : -(qb - s);
      double t0 = q / qa;
      double t1 = q != 0.0 ? qc / q : t0;
      if (t0 > t1) std::swap(t0, t1);
      for (double t : {t0, t1}) {
        const Vec3 p = o_S + t * d_S;
        if (std::abs(p.z()) <= h) consider(t, Vec3(p.x(), p.y(), 0.0));
      }
    }
  }
  // Caps: z = +-h with x^2 + y^2 <= r^2.
  if (d_S.z() != 0.0) {
    for (double zc : {-h, h}) {
      const double t = (zc - o_S.z()) / d_S.z();
      const Vec3 p = o_S + t * d_S;
      if (p.x() * p.x() + p.y() * p.y() <= r2) consider(t, Vec3(0.0, 0.0, zc > 0 ? 1.0 : -1.0));
    }
  }
  return best;
}

}  // namespace

// World AABB of the analytic shape at its current pose, padded for float.
void set_bounds(Analytic* a) {
  const Vec3 ext_S(a->radius, a->radius, a->cylinder ? a->half_height : a->radius);
  const Vec3 ext_W = a->R_WS.cwiseAbs() * ext_S;
  const double pad = 1e-4 * (1.0 + ext_W.maxCoeff() + a->t_W.cwiseAbs().maxCoeff());
  const Vec3 lo = a->t_W - ext_W - Vec3::Constant(pad);
  const Vec3 hi = a->t_W + ext_W + Vec3::Constant(pad);
  a->bounds.lower_x = static_cast<float>(lo.x());
  a->bounds.lower_y = static_cast<float>(lo.y());
  a->bounds.lower_z = static_cast<float>(lo.z());
  a->bounds.upper_x = static_cast<float>(hi.x());
  a->bounds.upper_y = static_cast<float>(hi.y());
  a->bounds.upper_z = static_cast<float>(hi.z());
}

void bounds_callback(const RTCBoundsFunctionArguments* args) {
  const auto* prims = static_cast<const std::vector<Analytic>*>(args->geometryUserPtr);
  *args->bounds_o = (*prims)[args->primID].bounds;
}

void intersect_callback(const RTCIntersectFunctionNArguments* args) {
  const auto* prims = static_cast<const std::vector<Analytic>*>(args->geometryUserPtr);
  const Analytic& a = (*prims)[args->primID];
  const unsigned n = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    const Vec3 o_W(RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i));
    const Vec3 d_W(RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i));
    const Vec3 o_S = a.R_SW * (o_W - a.t_W);
    const Vec3 d_S = a.R_SW * d_W;
    Vec3 n_S;
    const double t = intersect_shape(a, o_S, d_S, RTCRayN_tnear(ray, n, i), RTCRayN_tfar(ray, n, i), &n_S);
    if (t < 0.0) continue;
    const float tf = static_cast<float>(t);
    if (!(tf <= RTCRayN_tfar(ray, n, i))) continue;
    RTCRayN_tfar(ray, n, i) = tf;
    const Vec3 n_W = a.R_WS * n_S;
    RTCHitN_Ng_x(hit, n, i) = static_cast<float>(n_W.x());
    RTCHitN_Ng_y(hit, n, i) = static_cast<float>(n_W.y());
    RTCHitN_Ng_z(hit, n, i) = static_cast<float>(n_W.z());
    RTCHitN_u(hit, n, i) = 0.0f;
    RTCHitN_v(hit, n, i) = 0.0f;
    RTCHitN_primID(hit, n, i) = args->primID;
    RTCHitN_geomID(hit, n, i) = args->geomID;
    RTCHitN_instID(hit, n, i, 0) = args->context->instID[0];
  }
}

}  // namespace apfsim::sim::embree_analytic
