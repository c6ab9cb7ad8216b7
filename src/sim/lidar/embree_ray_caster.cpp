#include "sim/lidar/embree_ray_caster.hpp"

#include "sim/lidar/embree_analytic.hpp"
#include "sim/lidar/embree_rays.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace apfsim::sim {

namespace {

using embree_analytic::Analytic;
using embree_rays::GroundPlane;
using embree_rays::RaySoA;

void error_callback(void* user, RTCError code, const char* str) {
  auto* last = static_cast<std::string*>(user);
  *last = "Embree error " + std::to_string(static_cast<int>(code)) + ": " + (str ? str : "");
}

// The corners of a box of full size `size_m` in its own frame (bit 0 = +x,
// bit 1 = +y, bit 2 = +z) and its 12 triangles (two per face).
std::vector<Vec3> box_corners_S(const Vec3& size_m) {
  const Vec3 h = 0.5 * size_m;
  std::vector<Vec3> v;
  for (int c = 0; c < 8; ++c) v.emplace_back((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(), (c & 4) ? h.z() : -h.z());
  return v;
}
const std::vector<Eigen::Vector3i>& box_triangles() {
  static const std::vector<Eigen::Vector3i> tris = {
      {0, 2, 6}, {0, 6, 4},  // -x
      {1, 5, 7}, {1, 7, 3},  // +x
      {0, 4, 5}, {0, 5, 1},  // -y
      {2, 3, 7}, {2, 7, 6},  // +y
      {0, 1, 3}, {0, 3, 2},  // -z
      {4, 6, 7}, {4, 7, 5},  // +z
  };
  return tris;
}

// Writes X * p_S for every vertex into an Embree FLOAT3 vertex buffer.
void write_vertices(const Eigen::Isometry3d& X_WS, const std::vector<Vec3>& vertices_S, float* v) {
  for (size_t i = 0; i < vertices_S.size(); ++i) {
    const Vec3 p_W = X_WS * vertices_S[i];
    for (int k = 0; k < 3; ++k) v[3 * i + static_cast<size_t>(k)] = static_cast<float>(p_W[k]);
  }
}

struct CastJob;

// One Embree scene and what its hits mean.
struct EmbreeLayer {
  RTCScene scene = nullptr;
  std::vector<int> object_of_geom;   // geomID -> obstacle index / kHitGround
  unsigned analytic_geom = RTC_INVALID_GEOMETRY_ID;
  std::vector<Analytic> analytic;    // user primitives (primID = index)
  float bounds_lo[3] = {0.0f, 0.0f, 0.0f}, bounds_hi[3] = {-1.0f, -1.0f, -1.0f};  // of the committed scene
  void read_bounds() {
    RTCBounds b;
    rtcGetSceneBounds(scene, &b);
    bounds_lo[0] = b.lower_x, bounds_lo[1] = b.lower_y, bounds_lo[2] = b.lower_z;
    bounds_hi[0] = b.upper_x, bounds_hi[1] = b.upper_y, bounds_hi[2] = b.upper_z;
  }
  int object(unsigned geom, unsigned prim) const {
    return geom == analytic_geom ? analytic[prim].object : object_of_geom[geom];
  }
};

}  // namespace

struct EmbreeRayCaster::Impl {
  RTCDevice device = nullptr;
  Vec3 origin_W_m = Vec3::Zero();  // the scene's frame: world minus this (the constructor's frame_origin_W_m)
  Eigen::Isometry3d local(Eigen::Isometry3d X_W) const {
    X_W.translation() -= origin_W_m;
    return X_W;
  }
  std::string last_error;
  // Static obstacles: built once, never modified.
  EmbreeLayer fixed;
  // Moving obstacles (motion.moving()), re-placed by set_time: a dynamic
  // scene of refitted triangle meshes and one user geometry. With no moving
  // obstacles it has no scene and is never cast against.
  EmbreeLayer moving;
  struct MovingMesh {
    RTCGeometry geom = nullptr;   // owned by moving.scene
    float* vertices_W = nullptr;  // its vertex buffer (FLOAT3)
    std::vector<Vec3> vertices_S;
    Shape pose_only;              // X_WS and motion (no mesh), for pose_at
  };
  std::vector<MovingMesh> moving_meshes;
  std::vector<Shape> moving_analytic_pose;  // parallel to moving.analytic
  double time_s = 0.0;                      // moving obstacles are at their pose at this time
  std::vector<RTCRayHit> stream;            // scratch for kStream
  RaySoA rays;                              // scratch: the cast's rays
  DirectionsF dirs_f;                       // scratch: cast()'s directions in float

  ~Impl() {
    if (moving.scene) rtcReleaseScene(moving.scene);
    if (fixed.scene) rtcReleaseScene(fixed.scene);
    if (device) rtcReleaseDevice(device);
  }

  void check(const char* what) {
    if (!last_error.empty()) throw std::runtime_error(std::string("EmbreeRayCaster: ") + what + ": " + last_error);
  }

  RTCScene new_scene(RTCSceneFlags flags, RTCBuildQuality quality) {
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, quality);
    rtcSetSceneFlags(scene, flags);
    return scene;
  }

  static unsigned attach(EmbreeLayer* layer, RTCGeometry g, int object) {
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(layer->scene, g);
    rtcReleaseGeometry(g);  // the scene keeps its reference
    if (layer->object_of_geom.size() <= id) layer->object_of_geom.resize(id + 1, kNoHit);
    layer->object_of_geom[id] = object;
    return id;
  }

  // A triangle geometry with X_WS * vertices_S; returns it (nullptr if there
  // are no triangles) and its vertex buffer in *vertex_buffer.
  RTCGeometry add_triangles(EmbreeLayer* layer, const Eigen::Isometry3d& X_WS, const std::vector<Vec3>& vertices_S,
                            const std::vector<Eigen::Vector3i>& triangles, int object, bool refit,
                            float** vertex_buffer = nullptr) {
    if (triangles.empty()) return nullptr;
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (refit) rtcSetGeometryBuildQuality(g, RTC_BUILD_QUALITY_REFIT);  // rigid motion: same topology
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), vertices_S.size()));
    write_vertices(X_WS, vertices_S, v);
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), triangles.size()));
    for (size_t i = 0; i < triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) idx[3 * i + static_cast<size_t>(k)] = static_cast<unsigned>(triangles[i][k]);
    }
    attach(layer, g, object);
    if (vertex_buffer) *vertex_buffer = v;
    return g;
  }

  GroundPlane ground;

  void set_ground(const Vec3& centre_W_m) {
    const double e = 1000.0;
    const double cx = centre_W_m.x() - origin_W_m.x(), cy = centre_W_m.y() - origin_W_m.y();
    ground.on = true;
    ground.z = static_cast<float>(-origin_W_m.z());
    ground.x_lo = static_cast<float>(cx - e);
    ground.x_hi = static_cast<float>(cx + e);
    ground.y_lo = static_cast<float>(cy - e);
    ground.y_hi = static_cast<float>(cy + e);
  }

  // Obstacle `object` at pose X_WS into `layer`; moving ones are remembered
  // for set_time.
  void add_obstacle(EmbreeLayer* layer, const Shape& s, const Eigen::Isometry3d& X_WS, int object) {
    const bool is_moving = layer == &moving;
    Shape pose_only;
    pose_only.X_WS = s.X_WS;
    pose_only.motion = s.motion;
    if (s.kind == Shape::Kind::kSphere || s.kind == Shape::Kind::kCylinder) {
      Analytic a;
      a.cylinder = s.kind == Shape::Kind::kCylinder;
      a.R_WS = X_WS.rotation();
      a.R_SW = a.R_WS.transpose();
      a.t_W = X_WS.translation();
      a.radius = s.radius_m;
      a.half_height = 0.5 * s.height_m;
      a.object = object;
      embree_analytic::set_bounds(&a);
      layer->analytic.push_back(a);
      if (is_moving) moving_analytic_pose.push_back(pose_only);
      return;
    }
    std::vector<Vec3> vertices_S;
    if (s.kind == Shape::Kind::kBox) {
      vertices_S = box_corners_S(s.box_size_m);
    } else {
      vertices_S.reserve(s.mesh.vertices_m.size());
      for (const auto& p : s.mesh.vertices_m) vertices_S.push_back(p.cast<double>());
    }
    const auto& tris = s.kind == Shape::Kind::kBox ? box_triangles() : s.mesh.triangles;
    float* vertices_W = nullptr;
    RTCGeometry g = add_triangles(layer, X_WS, vertices_S, tris, object, is_moving, &vertices_W);
    if (is_moving && g != nullptr) moving_meshes.push_back({g, vertices_W, std::move(vertices_S), pose_only});
  }

  // The sphere/cylinder user geometry of a layer (none without such shapes).
  void add_analytic_geometry(EmbreeLayer* layer) {
    if (layer->analytic.empty()) return;
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(layer->analytic.size()));
    rtcSetGeometryUserData(g, &layer->analytic);
    rtcSetGeometryBoundsFunction(g, embree_analytic::bounds_callback, nullptr);
    rtcSetGeometryIntersectFunction(g, embree_analytic::intersect_callback);
    layer->analytic_geom = attach(layer, g, kNoHit);  // resolved per primitive
  }

  // One scan in each mode (defined below).
  void cast_single(CastJob* job);
  void cast_stream(CastJob* job);
  void cast_packet16(CastJob* job, SimdLevel level);

  // Moves the moving obstacles to their pose at t_s and rebuilds (refits) the
  // moving scene: work proportional to the moving geometry only.
  void place_moving(double t_s) {
    for (MovingMesh& mm : moving_meshes) {
      write_vertices(local(pose_at(mm.pose_only, t_s)), mm.vertices_S, mm.vertices_W);
      rtcUpdateGeometryBuffer(mm.geom, RTC_BUFFER_TYPE_VERTEX, 0);
      rtcCommitGeometry(mm.geom);
    }
    if (moving.analytic_geom != RTC_INVALID_GEOMETRY_ID) {
      for (size_t i = 0; i < moving.analytic.size(); ++i) {
        moving.analytic[i].t_W = pose_at(moving_analytic_pose[i], t_s).translation() - origin_W_m;
        embree_analytic::set_bounds(&moving.analytic[i]);
      }
      rtcCommitGeometry(rtcGetGeometry(moving.scene, moving.analytic_geom));
    }
    rtcCommitScene(moving.scene);
    moving.read_bounds();
    time_s = t_s;
  }
};

EmbreeRayCaster::EmbreeRayCaster(const WorldGeometry& geometry, Mode mode, const Vec3& frame_origin_W_m)
    : impl_(std::make_unique<Impl>()), mode_(mode) {
  Impl& m = *impl_;
  m.origin_W_m = frame_origin_W_m;
  // One build thread: the scenes are tiny and the machine is shared.
  m.device = rtcNewDevice("threads=1");
  if (!m.device) throw std::runtime_error("EmbreeRayCaster: rtcNewDevice failed");
  rtcSetDeviceErrorFunction(m.device, error_callback, &m.last_error);
  // Robust traversal: rays through shared triangle edges (box edges, mesh
  // edges) never slip between the two triangles.
  m.fixed.scene = m.new_scene(RTC_SCENE_FLAG_ROBUST, RTC_BUILD_QUALITY_HIGH);
  if (has_moving_obstacles(geometry)) {
    // Rebuilt at every set_time: the two-level low-quality build, whose
    // per-geometry REFIT only refits the meshes' BVHs.
    m.moving.scene = m.new_scene(static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC),
                                 RTC_BUILD_QUALITY_LOW);
  }
  m.check("scene creation");

  if (geometry.ground) m.set_ground(geometry.ground_centre_W_m);
  for (size_t i = 0; i < geometry.obstacles.size(); ++i) {
    const Shape& s = geometry.obstacles[i];
    const bool moving = s.motion.moving();
    m.add_obstacle(moving ? &m.moving : &m.fixed, s, m.local(moving ? pose_at(s, 0.0) : s.X_WS), static_cast<int>(i));
  }
  m.add_analytic_geometry(&m.fixed);
  rtcCommitScene(m.fixed.scene);
  m.fixed.read_bounds();
  if (m.moving.scene) {
    m.add_analytic_geometry(&m.moving);
    rtcCommitScene(m.moving.scene);
    m.moving.read_bounds();
  }
  m.check("scene commit");
}

void EmbreeRayCaster::set_time(double t_s) {
  Impl& m = *impl_;
  if (m.moving.scene == nullptr || t_s == m.time_s) return;
  m.place_moving(t_s);
}

EmbreeRayCaster::~EmbreeRayCaster() = default;

namespace {

// One scan's rays: origin (float, as Embree takes it), the rays (prepared
// by embree_rays::prepare, or by prepare_ray packet by packet) and where
// the hits go.
struct CastJob {
  size_t n = 0;                           // rays
  float ox = 0.0f, oy = 0.0f, oz = 0.0f;  // origin, world, m
  float tfar = 0.0f;                      // range_max, m
  size_t rays_per_column = 1;             // set_layout: kPacket16 groups columns
  const RaySoA* rays = nullptr;           // kSingle, kStream: directions and tfar per ray
  const DirectionsF* dirs_S = nullptr;    // kPacket16: sensor-frame directions
  const DirectionsF* dirs_blocked = nullptr;  // kPacket16: the same by ScanPattern's blocks, or null
  embree_rays::RayFrame frame{};          // kPacket16: what prepare_ray needs
  // kPacket16: the packets that surely miss a layer's box skip that layer
  // (null: the origin is inside the box, every packet is cast).
  const embree_rays::CullBox* fixed_cull = nullptr;
  const embree_rays::CullBox* moving_cull = nullptr;
  embree_rays::CullBox fixed_box, moving_box;
  size_t skipped = 0;  // (packet, layer) casts left out
  RayHits* out = nullptr;
  RTCIntersectContext ctx;
};

// A hit (geom valid) of ray i in `layer` at distance t (m) into out.
inline void record(const EmbreeLayer& layer, RayHits* out, size_t i, unsigned geom, unsigned prim, float t) {
  if (geom == RTC_INVALID_GEOMETRY_ID) return;
  out->range_m[i] = t;
  out->object[i] = layer.object(geom, prim);
}

void fill_ray(const CastJob& job, size_t i, RTCRay* r) {
  const RaySoA& rays = *job.rays;
  r->org_x = job.ox;
  r->org_y = job.oy;
  r->org_z = job.oz;
  r->tnear = 0.0f;
  r->dir_x = rays.dx[i];
  r->dir_y = rays.dy[i];
  r->dir_z = rays.dz[i];
  r->time = 0.0f;
  r->tfar = rays.tfar[i];
  r->mask = 0xFFFFFFFFu;
  r->id = static_cast<unsigned>(i);
  r->flags = 0;
}

// The lanes' fields Embree never writes (origin, tnear, time, mask, flags,
// and id, which nothing reads: the lane's number), set once for all the
// packets of a cast.
void init_packet(const CastJob& job, RTCRayHit16* p) {
  for (size_t k = 0; k < 16; ++k) {
    p->ray.org_x[k] = job.ox;
    p->ray.org_y[k] = job.oy;
    p->ray.org_z[k] = job.oz;
    p->ray.tnear[k] = 0.0f;
    p->ray.time[k] = 0.0f;
    p->ray.mask[k] = 0xFFFFFFFFu;
    p->ray.flags[k] = 0;
    p->ray.id[k] = static_cast<unsigned>(k);
  }
}

// A packet's results before they go out: lane k's range and object, the
// ground or a miss until an obstacle hit overwrites them.
struct LaneHits {
  float range[16];
  int object[16];
  APFSIM_INLINE_ALWAYS void record(const EmbreeLayer& layer, const RTCRayHit16& p, size_t cnt) {
    for (size_t k = 0; k < cnt; ++k) {
      if (p.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
      range[k] = p.ray.tfar[k];
      object[k] = layer.object(p.hit.geomID[k], p.hit.primID[k]);
    }
  }
};

// Lane k (k < cnt) holds the direction d[dir_of(k)], prepared here as
// prepare would; the other lanes are off. The fields init_packet set are
// left as they are (a cast only writes tfar and hit). kFull: cnt is 16 (no
// lane is off).
template <bool kFull, class DirOf>
APFSIM_INLINE_ALWAYS void fill_packet(const CastJob& job, const DirectionsF& d, size_t cnt, DirOf dir_of, int* valid,
                                      RTCRayHit16* p, LaneHits* lanes) {
  const float inf = std::numeric_limits<float>::infinity();
  for (size_t k = 0; k < 16; ++k) {
    const bool on = kFull || k < cnt;
    const size_t i = on ? dir_of(k) : 0;
    const embree_rays::PreparedRay r = embree_rays::prepare_ray(job.frame, d.x[i], d.y[i], d.z[i]);
    valid[k] = on ? -1 : 0;
    p->ray.dir_x[k] = on ? r.dx : 1.0f;
    p->ray.dir_y[k] = on ? r.dy : 0.0f;
    p->ray.dir_z[k] = on ? r.dz : 0.0f;
    p->ray.tfar[k] = on ? r.tfar : job.tfar;
    p->hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    p->hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    lanes->range[k] = r.ground ? r.tfar : inf;
    lanes->object[k] = r.ground ? kHitGround : kNoHit;
  }
}

// Whether a lane k < cnt of the packet may meet the box (always without one).
APFSIM_INLINE_ALWAYS bool may_meet(const embree_rays::CullBox* box, const RTCRayHit16& p, size_t cnt) {
  if (box == nullptr) return true;
  bool any = false;
  for (size_t k = 0; k < cnt; ++k) {
    any |= embree_rays::segment_may_meet(*box, p.ray.org_x[k], p.ray.org_y[k], p.ray.org_z[k], p.ray.dir_x[k],
                                         p.ray.dir_y[k], p.ray.dir_z[k], p.ray.tfar[k]);
  }
  return any;
}

// One packet, lane k (k < cnt) the ray ray_of(k), cast against the static
// layer and then, with tfar cut to its hits, against the moving one; each
// ray's range and object written once. A layer whose box no lane can reach
// is not cast against: Embree would find nothing there, and leave the
// packet as it is.
// Lane k's direction is d[dir_of(k)].
template <bool kFull = false, class RayOf, class DirOf>
APFSIM_INLINE_ALWAYS void cast_lanes(const EmbreeLayer& fixed, const EmbreeLayer* moving, CastJob* job, size_t cnt,
                                     RayOf ray_of, const DirectionsF& d, DirOf dir_of, RTCRayHit16* p, int* valid) {
  LaneHits lanes;
  fill_packet<kFull>(*job, d, cnt, dir_of, valid, p, &lanes);
  if (may_meet(job->fixed_cull, *p, cnt)) {
    rtcIntersect16(valid, fixed.scene, &job->ctx, p);
    lanes.record(fixed, *p, cnt);
  } else {
    ++job->skipped;
  }
  if (moving != nullptr) {
    if (may_meet(job->moving_cull, *p, cnt)) {
      for (size_t k = 0; k < 16; ++k) {
        p->hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        p->hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, moving->scene, &job->ctx, p);
      lanes.record(*moving, *p, cnt);
    } else {
      ++job->skipped;
    }
  }
  for (size_t k = 0; k < cnt; ++k) {
    job->out->range_m[ray_of(k)] = lanes.range[k];
    job->out->object[ray_of(k)] = lanes.object[k];
  }
}

void clear_hit(RTCHit* h) {
  h->geomID = RTC_INVALID_GEOMETRY_ID;
  h->instID[0] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace

// Every mode casts against the static scene first and then, if there are
// moving obstacles, against the moving scene with tfar cut to the static
// hit: a moving hit found there is the nearer one and overwrites it.
void EmbreeRayCaster::Impl::cast_single(CastJob* job) {
  const bool with_moving = moving.scene != nullptr;
  RTCRayHit rh;
  for (size_t i = 0; i < job->n; ++i) {
    fill_ray(*job, i, &rh.ray);
    clear_hit(&rh.hit);
    rtcIntersect1(fixed.scene, &job->ctx, &rh);
    record(fixed, job->out, i, rh.hit.geomID, rh.hit.primID, rh.ray.tfar);
    if (!with_moving) continue;
    clear_hit(&rh.hit);
    rtcIntersect1(moving.scene, &job->ctx, &rh);
    record(moving, job->out, i, rh.hit.geomID, rh.hit.primID, rh.ray.tfar);
  }
}

void EmbreeRayCaster::Impl::cast_stream(CastJob* job) {
  const size_t n = job->n;
  if (n == 0) return;
  stream.resize(n);
  for (size_t i = 0; i < n; ++i) {
    fill_ray(*job, i, &stream[i].ray);
    clear_hit(&stream[i].hit);
  }
  rtcIntersect1M(fixed.scene, &job->ctx, stream.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
  for (size_t i = 0; i < n; ++i) record(fixed, job->out, i, stream[i].hit.geomID, stream[i].hit.primID, stream[i].ray.tfar);
  if (moving.scene == nullptr) return;
  for (size_t i = 0; i < n; ++i) clear_hit(&stream[i].hit);
  rtcIntersect1M(moving.scene, &job->ctx, stream.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
  for (size_t i = 0; i < n; ++i) record(moving, job->out, i, stream[i].hit.geomID, stream[i].hit.primID, stream[i].ray.tfar);
}

namespace {

// cast_packet16 at every SIMD level: the same operations, inlined whole
// into each level's function (packet16_baseline, _avx2, _avx512).
APFSIM_INLINE_ALWAYS void packet16_body(const EmbreeLayer& fixed, const EmbreeLayer* with_moving, CastJob* job) {
  const size_t n = job->n;
  alignas(64) RTCRayHit16 p;  // rtcIntersect16 needs 64-byte aligned packets and masks
  alignas(64) int valid[16];
  size_t idx[16];
  init_packet(*job, &p);
  auto listed = [&](size_t k) { return idx[k]; };
  const size_t per_column = job->rays_per_column;
  if (per_column > 1 && n % per_column == 0) {
    // One channel over 16 consecutive columns: neighbouring azimuths at one
    // elevation stay together through the BVH (about 3x fewer node visits
    // than the 16 elevations of one column, which fan out over 30 deg).
    const size_t columns = n / per_column;
    size_t c0 = 0;
    // Whole blocks of 16 columns: lane k is ray first + k * per_column,
    // written at that fixed stride (no index array, every lane lit), its
    // direction read from the pattern's blocks where given (16 in a row).
    static_assert(ScanPattern::kBlockColumns == 16, "a block is a packet's 16 columns");
    const DirectionsF* blocked = job->dirs_blocked;
    for (; c0 + 16 <= columns; c0 += 16) {
      for (size_t ch = 0; ch < per_column; ++ch) {
        const size_t first = c0 * per_column + ch;
        auto ray_of = [=](size_t k) { return first + k * per_column; };
        if (blocked != nullptr) {
          const size_t base = (c0 / 16 * per_column + ch) * 16;
          cast_lanes<true>(fixed, with_moving, job, 16, ray_of, *blocked, [=](size_t k) { return base + k; }, &p, valid);
        } else {
          cast_lanes<true>(fixed, with_moving, job, 16, ray_of, *job->dirs_S, ray_of, &p, valid);
        }
      }
    }
    for (; c0 < columns; c0 += 16) {
      const size_t cnt = std::min<size_t>(16, columns - c0);
      for (size_t ch = 0; ch < per_column; ++ch) {
        for (size_t k = 0; k < cnt; ++k) idx[k] = (c0 + k) * per_column + ch;
        cast_lanes(fixed, with_moving, job, cnt, listed, *job->dirs_S, listed, &p, valid);
      }
    }
    return;
  }
  for (size_t base = 0; base < n; base += 16) {
    const size_t cnt = std::min<size_t>(16, n - base);
    for (size_t k = 0; k < cnt; ++k) idx[k] = base + k;
    cast_lanes(fixed, with_moving, job, cnt, listed, *job->dirs_S, listed, &p, valid);
  }
}

void packet16_baseline(const EmbreeLayer& fixed, const EmbreeLayer* moving, CastJob* job) {
  packet16_body(fixed, moving, job);
}
#if APFSIM_HAS_SIMD_LEVELS
APFSIM_TARGET_AVX2 void packet16_avx2(const EmbreeLayer& fixed, const EmbreeLayer* moving, CastJob* job) {
  packet16_body(fixed, moving, job);
}
APFSIM_TARGET_AVX512 void packet16_avx512(const EmbreeLayer& fixed, const EmbreeLayer* moving, CastJob* job) {
  packet16_body(fixed, moving, job);
}
#endif

}  // namespace

void EmbreeRayCaster::Impl::cast_packet16(CastJob* job, SimdLevel level) {
  const EmbreeLayer* with_moving = moving.scene != nullptr ? &moving : nullptr;
#if APFSIM_HAS_SIMD_LEVELS
  if (level == SimdLevel::kAvx512) return packet16_avx512(fixed, with_moving, job);
  if (level == SimdLevel::kAvx2) return packet16_avx2(fixed, with_moving, job);
#else
  (void)level;
#endif
  packet16_baseline(fixed, with_moving, job);
}

SimdLevel EmbreeRayCaster::set_simd(SimdLevel level) {
  simd_ = simd_clamp(level);
  return simd_;
}

void EmbreeRayCaster::cast(const Vec3& origin_W_m, const Mat3& R_WS, const std::vector<Vec3>& dirs_S,
                           double range_max_m, RayHits* out) {
  impl_->dirs_f = to_float(dirs_S);
  cast_floats(origin_W_m, R_WS, impl_->dirs_f, range_max_m, out);
}

void EmbreeRayCaster::cast_scan(const Vec3& origin_W_m, const Mat3& R_WS, const ScanPattern& pattern,
                                double range_max_m, RayHits* out) {
  // The pattern's blocks are laid out for packets of its own channels.
  const bool blocks = mode_ == Mode::kPacket16 && rays_per_column_ == pattern.channels();
  cast_floats(origin_W_m, R_WS, pattern.directions_S_f(), range_max_m, out,
              blocks ? &pattern.directions_S_f_blocked() : nullptr);
}

void EmbreeRayCaster::cast_floats(const Vec3& origin_W_m, const Mat3& R_WS, const DirectionsF& dirs_S,
                                  double range_max_m, RayHits* out, const DirectionsF* dirs_blocked) {
  CastJob job;
  job.n = dirs_S.x.size();
  const Vec3& o = impl_->origin_W_m;
  job.ox = static_cast<float>(origin_W_m.x() - o.x());
  job.oy = static_cast<float>(origin_W_m.y() - o.y());
  job.oz = static_cast<float>(origin_W_m.z() - o.z());
  job.tfar = static_cast<float>(range_max_m);
  job.rays_per_column = static_cast<size_t>(rays_per_column_);
  job.out = out;
  const Eigen::Matrix3f R_f = R_WS.cast<float>();
  if (mode_ == Mode::kPacket16) {
    // Each packet prepares its own rays (prepare_ray): no pass over every
    // ray before the cast, and each ray's hit written once.
    job.dirs_S = &dirs_S;
    job.dirs_blocked = dirs_blocked;
    job.frame = embree_rays::ray_frame(R_f, job.ox, job.oy, job.oz, job.tfar, impl_->ground);
    const float origin[3] = {job.ox, job.oy, job.oz};
    // A layer's box, and the packets tested against it only from outside.
    auto cull = [&](const EmbreeLayer& layer, embree_rays::CullBox* box) -> const embree_rays::CullBox* {
      *box = embree_rays::cull_box(layer.bounds_lo, layer.bounds_hi, origin, job.tfar);
      return box->contains(job.ox, job.oy, job.oz) ? nullptr : box;
    };
    job.fixed_cull = cull(impl_->fixed, &job.fixed_box);
    if (impl_->moving.scene != nullptr) job.moving_cull = cull(impl_->moving, &job.moving_box);
    out->range_m.resize(job.n);
    out->object.resize(job.n);
  } else {
    embree_rays::prepare(dirs_S, R_f, job.ox, job.oy, job.oz, job.tfar, impl_->ground, &impl_->rays, out);
    job.rays = &impl_->rays;
  }
  rtcInitIntersectContext(&job.ctx);
  job.ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  switch (mode_) {
    case Mode::kSingle:
      impl_->cast_single(&job);
      break;
    case Mode::kStream:
      impl_->cast_stream(&job);
      break;
    case Mode::kPacket16:
      impl_->cast_packet16(&job, simd_);
      break;
  }
  last_skipped_ = job.skipped;
}

}  // namespace apfsim::sim
