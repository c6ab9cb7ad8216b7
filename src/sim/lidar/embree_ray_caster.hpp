// Fast ray caster: an Embree 3 scene built from the same WorldGeometry the
// Bullet world is built from.
//
// Geometry representation (no tessellation error anywhere):
//  - boxes: 12 triangles (exact),
//  - meshes: their triangles as given, vertices transformed to the world,
//  - spheres and cylinders: one Embree user geometry whose intersect callback
//    solves the ray-sphere / ray-cylinder (side + flat caps) equations in
//    double precision in the shape frame (exact up to float output),
//  - ground: the plane z = 0 within 1000 m of WorldGeometry::ground_centre_W_m
//    in x and y (the top face of BulletStaticGeometry's ground box), not in
//    the BVH: each ray meets it in closed form, t = (z_g - o_z) / d_z in
//    float, and Embree then looks only for obstacles nearer than that t. (As
//    a quad in the BVH it cost a fifth of a scan: every ray's traversal
//    starts in a 2 km box.)
//
// Packets (kPacket16) from an origin outside a scene's bounds are first
// tested against those bounds, grown by a margin over float rounding
// (embree_rays::cull_box): a packet none of whose rays can reach them is not
// cast against that scene. A world seen from outside (S1's wall, or far
// obstacles) skips most of its packets; from inside, nothing is tested.
//
// Moving obstacles (Shape::motion.moving()) live in a second, dynamic scene
// of the same representation, re-placed by set_time at their closed-form
// pose (mesh and box vertices rewritten from the shape frame and the meshes'
// BVHs refitted; sphere/cylinder centres and bounds moved). Every ray is cast
// against the static scene and then against the moving one up to the static
// hit. A world without moving obstacles has no second scene: casts and
// set_time cost exactly what they did without motion.
#pragma once

#include "core/geometry.hpp"
#include "core/simd.hpp"
#include "sim/lidar/ray_caster.hpp"

#include <memory>

namespace apfsim::sim {

class EmbreeRayCaster final : public RayCaster {
 public:
  // How rays are handed to Embree.
  enum class Mode {
    kSingle,    // rtcIntersect1, one ray at a time
    kStream,    // rtcIntersect1M over the whole scan
    kPacket16,  // rtcIntersect16, 16 rays per packet: one channel of 16 consecutive columns
                // after set_layout (the Lidar's), else 16 consecutive rays
  };

  // Throws std::runtime_error if Embree fails to create the device or scene.
  // frame_origin_W_m: the scene's float coordinates are the world's minus
  // it (a mission far from the world origin passes its start's grid point,
  // grid_origin_W_m, and keeps the precision it has near the origin).
  explicit EmbreeRayCaster(const WorldGeometry& geometry, Mode mode = Mode::kPacket16,
                           const Vec3& frame_origin_W_m = Vec3::Zero());
  ~EmbreeRayCaster() override;
  EmbreeRayCaster(const EmbreeRayCaster&) = delete;
  EmbreeRayCaster& operator=(const EmbreeRayCaster&) = delete;

  void set_mode(Mode mode) { mode_ = mode; }
  Mode mode() const { return mode_; }

  // Places the moving obstacles at their pose at t_s (s) (they are at t = 0
  // after construction). Cost proportional to the moving geometry; nothing
  // without moving obstacles or when t_s is the time already set. Does not
  // throw (per-scan code).
  void set_time(double t_s) override;
  void cast(const Vec3& origin_W_m, const Mat3& R_WS, const std::vector<Vec3>& dirs_S,
            double range_max_m, RayHits* out) override;
  // Takes the pattern's float directions (cast converts dirs_S to the same
  // floats first): the same hits.
  void cast_scan(const Vec3& origin_W_m, const Mat3& R_WS, const ScanPattern& pattern, double range_max_m,
                 RayHits* out) override;
  const char* name() const override { return "embree"; }
  // Packet mode: how many (packet, scene) casts the last cast left out
  // because no ray of the packet could reach that scene's bounds (from an
  // origin outside them). Those rays' hits are what Embree would have
  // given: it finds nothing outside the bounds.
  size_t last_cast_skipped() const { return last_skipped_; }
  void set_layout(int rays_per_column) override { rays_per_column_ = rays_per_column < 1 ? 1 : rays_per_column; }
  // The vector level the packet mode's own arithmetic (each packet's rays,
  // its lanes' hits) runs at: simd_default() unless set. Every level gives
  // the same hits bit for bit (core/simd.hpp). Returns the level set: the
  // one asked for, or the CPU's best if that is lower.
  SimdLevel set_simd(SimdLevel level);
  SimdLevel simd() const { return simd_; }

 private:
  struct Impl;
  // dirs_blocked: dirs_S by ScanPattern's blocks (directions_S_f_blocked),
  // for packets of rays_per_column_ channels; null to read dirs_S itself.
  void cast_floats(const Vec3& origin_W_m, const Mat3& R_WS, const DirectionsF& dirs_S, double range_max_m,
                   RayHits* out, const DirectionsF* dirs_blocked = nullptr);
  std::unique_ptr<Impl> impl_;
  Mode mode_;
  int rays_per_column_ = 1;
  size_t last_skipped_ = 0;
  SimdLevel simd_ = simd_default();
};

}  // namespace apfsim::sim
