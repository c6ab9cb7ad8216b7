// Fast ray caster: an Embree 3 scene built from the same WorldGeometry the
// Bullet world is built from.
//
// Geometry representation (no tessellation error anywhere):
//  - boxes: 12 triangles (exact),
//  - meshes: their triangles as given, vertices transformed to the world,
//  - spheres and cylinders: one Embree user geometry whose intersect callback
//    solves the ray-sphere / ray-cylinder (side + flat caps) equations in
//    double precision in the shape frame (exact up to float output),
//  - ground: one quad z = 0, |x|, |y| <= 1000 m (the top face of
//    BulletStaticGeometry's ground box).
#pragma once

#include "core/geometry.hpp"
#include "sim/lidar/ray_caster.hpp"

#include <memory>

namespace apfsim::sim {

class EmbreeRayCaster final : public RayCaster {
 public:
  // How rays are handed to Embree.
  enum class Mode {
    kSingle,    // rtcIntersect1, one ray at a time
    kStream,    // rtcIntersect1M over the whole scan
    kPacket16,  // rtcIntersect16, 16 consecutive rays per packet (one VLP-16 column)
  };

  // Throws std::runtime_error if Embree fails to create the device or scene.
  explicit EmbreeRayCaster(const WorldGeometry& geometry, Mode mode = Mode::kPacket16);
  ~EmbreeRayCaster() override;
  EmbreeRayCaster(const EmbreeRayCaster&) = delete;
  EmbreeRayCaster& operator=(const EmbreeRayCaster&) = delete;

  void set_mode(Mode mode) { mode_ = mode; }
  Mode mode() const { return mode_; }

  void cast(const Vec3& origin_W_m, const Mat3& R_WS, const std::vector<Vec3>& dirs_S,
            double range_max_m, RayHits* out) override;
  const char* name() const override { return "embree"; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Mode mode_;
};

}  // namespace apfsim::sim
