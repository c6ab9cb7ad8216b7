#include "sim/lidar/embree_ray_caster.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace apfsim::sim {

namespace {

// A sphere or a cylinder, intersected analytically in the shape frame.
struct Analytic {
  bool cylinder = false;
  Mat3 R_SW = Mat3::Identity();  // world -> shape rotation
  Mat3 R_WS = Mat3::Identity();
  Vec3 t_W = Vec3::Zero();       // shape origin in the world
  double radius = 0.5;
  double half_height = 0.5;      // cylinder only
  int object = 0;                // obstacle index
  RTCBounds bounds{};
};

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

void analytic_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* prims = static_cast<const std::vector<Analytic>*>(args->geometryUserPtr);
  *args->bounds_o = (*prims)[args->primID].bounds;
}

void analytic_intersect(const RTCIntersectFunctionNArguments* args) {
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

void error_callback(void* user, RTCError code, const char* str) {
  auto* last = static_cast<std::string*>(user);
  *last = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (str ? str : "");
}

}  // namespace

struct EmbreeRayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::string last_error;
  std::vector<int> object_of_geom;   // geomID -> obstacle index / kHitGround
  unsigned analytic_geom = RTC_INVALID_GEOMETRY_ID;
  std::vector<Analytic> analytic;    // user primitives (primID = index)
  std::vector<RTCRayHit> stream;     // scratch for kStream

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void check(const char* what) {
    if (!last_error.empty()) throw std::runtime_error(std::string("EmbreeRayCaster: ") + what + ": " + last_error);
  }

  void attach(RTCGeometry g, int object) {
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    if (object_of_geom.size() <= id) object_of_geom.resize(id + 1, kNoHit);
    object_of_geom[id] = object;
  }

  void add_triangles(const std::vector<Vec3>& vertices_W, const std::vector<Eigen::Vector3i>& triangles,
                     int object) {
    if (triangles.empty()) return;
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), vertices_W.size()));
    for (size_t i = 0; i < vertices_W.size(); ++i) {
      for (int k = 0; k < 3; ++k) v[3 * i + static_cast<size_t>(k)] = static_cast<float>(vertices_W[i][k]);
    }
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), triangles.size()));
    for (size_t i = 0; i < triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) idx[3 * i + static_cast<size_t>(k)] = static_cast<unsigned>(triangles[i][k]);
    }
    attach(g, object);
  }
};

EmbreeRayCaster::EmbreeRayCaster(const WorldGeometry& geometry, Mode mode)
    : impl_(std::make_unique<Impl>()), mode_(mode) {
  Impl& m = *impl_;
  // One build thread: the scenes are tiny and the machine is shared.
  m.device = rtcNewDevice("threads=1");
  if (!m.device) throw std::runtime_error("EmbreeRayCaster: rtcNewDevice failed");
  rtcSetDeviceErrorFunction(m.device, error_callback, &m.last_error);
  m.scene = rtcNewScene(m.device);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  // Robust traversal: rays through shared triangle edges (box edges, mesh
  // edges) never slip between the two triangles.
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  m.check("scene creation");

  if (geometry.ground) {
    RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_QUAD);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 4));
    const float e = 1000.0f;
    const float quad[12] = {-e, -e, 0, e, -e, 0, e, e, 0, -e, e, 0};
    std::copy(quad, quad + 12, v);
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(unsigned), 1));
    for (unsigned k = 0; k < 4; ++k) idx[k] = k;
    m.attach(g, kHitGround);
  }

  for (size_t i = 0; i < geometry.obstacles.size(); ++i) {
    const Shape& s = geometry.obstacles[i];
    const int object = static_cast<int>(i);
    switch (s.kind) {
      case Shape::Kind::kBox: {
        const Vec3 h = 0.5 * s.box_size_m;
        std::vector<Vec3> v;
        for (int c = 0; c < 8; ++c) {
          const Vec3 p_S((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(), (c & 4) ? h.z() : -h.z());
          v.push_back(s.X_WS * p_S);
        }
        // Two triangles per face; corner bit 0 = +x, bit 1 = +y, bit 2 = +z.
        const std::vector<Eigen::Vector3i> tris = {
            {0, 2, 6}, {0, 6, 4},  // -x
            {1, 5, 7}, {1, 7, 3},  // +x
            {0, 4, 5}, {0, 5, 1},  // -y
            {2, 3, 7}, {2, 7, 6},  // +y
            {0, 1, 3}, {0, 3, 2},  // -z
            {4, 6, 7}, {4, 7, 5},  // +z
        };
        m.add_triangles(v, tris, object);
        break;
      }
      case Shape::Kind::kMesh: {
        std::vector<Vec3> v;
        v.reserve(s.mesh.vertices_m.size());
        for (const auto& p : s.mesh.vertices_m) v.push_back(s.X_WS * p.cast<double>());
        m.add_triangles(v, s.mesh.triangles, object);
        break;
      }
      case Shape::Kind::kSphere:
      case Shape::Kind::kCylinder: {
        Analytic a;
        a.cylinder = s.kind == Shape::Kind::kCylinder;
        a.R_WS = s.X_WS.rotation();
        a.R_SW = a.R_WS.transpose();
        a.t_W = s.X_WS.translation();
        a.radius = s.radius_m;
        a.half_height = 0.5 * s.height_m;
        a.object = object;
        // World AABB of the shape's local bounding box, padded for float.
        const Vec3 ext_S(a.radius, a.radius, a.cylinder ? a.half_height : a.radius);
        const Vec3 ext_W = a.R_WS.cwiseAbs() * ext_S;
        const double pad = 1e-4 * (1.0 + ext_W.maxCoeff() + a.t_W.cwiseAbs().maxCoeff());
        const Vec3 lo = a.t_W - ext_W - Vec3::Constant(pad);
        const Vec3 hi = a.t_W + ext_W + Vec3::Constant(pad);
        a.bounds.lower_x = static_cast<float>(lo.x());
        a.bounds.lower_y = static_cast<float>(lo.y());
        a.bounds.lower_z = static_cast<float>(lo.z());
        a.bounds.upper_x = static_cast<float>(hi.x());
        a.bounds.upper_y = static_cast<float>(hi.y());
        a.bounds.upper_z = static_cast<float>(hi.z());
        m.analytic.push_back(a);
        break;
      }
    }
  }

  if (!m.analytic.empty()) {
    RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(m.analytic.size()));
    rtcSetGeometryUserData(g, &m.analytic);
    rtcSetGeometryBoundsFunction(g, analytic_bounds, nullptr);
    rtcSetGeometryIntersectFunction(g, analytic_intersect);
    m.attach(g, kNoHit);  // resolved per primitive
    m.analytic_geom = static_cast<unsigned>(m.object_of_geom.size() - 1);
  }
  rtcCommitScene(m.scene);
  m.check("scene commit");
}

EmbreeRayCaster::~EmbreeRayCaster() = default;

void EmbreeRayCaster::cast(const Vec3& origin_W_m, const Mat3& R_WS, const std::vector<Vec3>& dirs_S,
                           double range_max_m, RayHits* out) {
  Impl& m = *impl_;
  const size_t n = dirs_S.size();
  out->range_m.assign(n, std::numeric_limits<float>::infinity());
  out->object.assign(n, kNoHit);
  const float ox = static_cast<float>(origin_W_m.x());
  const float oy = static_cast<float>(origin_W_m.y());
  const float oz = static_cast<float>(origin_W_m.z());
  const float tfar = static_cast<float>(range_max_m);
  const Eigen::Matrix3f R = R_WS.cast<float>();

  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  auto resolve = [&](size_t i, unsigned geom, unsigned prim, float t) {
    if (geom == RTC_INVALID_GEOMETRY_ID) return;
    out->range_m[i] = t;
    out->object[i] = geom == m.analytic_geom ? m.analytic[prim].object : m.object_of_geom[geom];
  };
  auto fill = [&](RTCRay& r, size_t i) {
    const Eigen::Vector3f d = R * dirs_S[i].cast<float>();
    r.org_x = ox;
    r.org_y = oy;
    r.org_z = oz;
    r.tnear = 0.0f;
    r.dir_x = d.x();
    r.dir_y = d.y();
    r.dir_z = d.z();
    r.time = 0.0f;
    r.tfar = tfar;
    r.mask = 0xFFFFFFFFu;
    r.id = static_cast<unsigned>(i);
    r.flags = 0;
  };

  switch (mode_) {
    case Mode::kSingle: {
      RTCRayHit rh;
      for (size_t i = 0; i < n; ++i) {
        fill(rh.ray, i);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(m.scene, &ctx, &rh);
        resolve(i, rh.hit.geomID, rh.hit.primID, rh.ray.tfar);
      }
      break;
    }
    case Mode::kStream: {
      m.stream.resize(n);
      for (size_t i = 0; i < n; ++i) {
        fill(m.stream[i].ray, i);
        m.stream[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
        m.stream[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      }
      if (n > 0) rtcIntersect1M(m.scene, &ctx, m.stream.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
      for (size_t i = 0; i < n; ++i) resolve(i, m.stream[i].hit.geomID, m.stream[i].hit.primID, m.stream[i].ray.tfar);
      break;
    }
    case Mode::kPacket16: {
      alignas(64) RTCRayHit16 p;  // rtcIntersect16 needs 64-byte aligned packets and masks
      alignas(64) int valid[16];
      for (size_t base = 0; base < n; base += 16) {
        const size_t cnt = std::min<size_t>(16, n - base);
        for (size_t k = 0; k < 16; ++k) {
          const bool on = k < cnt;
          valid[k] = on ? -1 : 0;
          const Eigen::Vector3f d = on ? Eigen::Vector3f(R * dirs_S[base + k].cast<float>()) : Eigen::Vector3f(1, 0, 0);
          p.ray.org_x[k] = ox;
          p.ray.org_y[k] = oy;
          p.ray.org_z[k] = oz;
          p.ray.tnear[k] = 0.0f;
          p.ray.dir_x[k] = d.x();
          p.ray.dir_y[k] = d.y();
          p.ray.dir_z[k] = d.z();
          p.ray.time[k] = 0.0f;
          p.ray.tfar[k] = tfar;
          p.ray.mask[k] = 0xFFFFFFFFu;
          p.ray.id[k] = static_cast<unsigned>(base + k);
          p.ray.flags[k] = 0;
          p.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
          p.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, m.scene, &ctx, &p);
        for (size_t k = 0; k < cnt; ++k) resolve(base + k, p.hit.geomID[k], p.hit.primID[k], p.ray.tfar[k]);
      }
      break;
    }
  }
}

}  // namespace apfsim::sim
