// Ray casting back ends for the simulated LiDAR: one virtual call casts a
// whole scan.
#pragma once

#include "core/types.hpp"
#include "sim/lidar/scan_pattern.hpp"

#include <vector>

namespace apfsim::sim {

// What a ray hit: an obstacle index (>= 0, index into WorldGeometry::obstacles
// or the Bullet object's user index), the ground, or nothing.
constexpr int kHitGround = -1;
constexpr int kNoHit = -2;

// Result of one cast, one entry per ray (same order as the directions).
struct RayHits {
  std::vector<float> range_m;  // distance to the first hit; +infinity for a miss
  std::vector<int> object;     // obstacle index, kHitGround or kNoHit
};

class RayCaster {
 public:
  virtual ~RayCaster() = default;

  // Casts every unit direction dirs_S[i] (sensor frame), rotated into the world
  // by R_WS, from origin_W_m. A ray that hits nothing within range_max_m is a
  // miss. `out` is resized to dirs_S.size(). Not thread-safe (scratch buffers
  // are reused between calls): use one caster per thread.
  virtual void cast(const Vec3& origin_W_m, const Mat3& R_WS, const std::vector<Vec3>& dirs_S,
                    double range_max_m, RayHits* out) = 0;

  // cast() of a whole scan pattern's directions (what the Lidar calls). The
  // hits are those of cast(..., pattern.directions_S(), ...), bit for bit; a
  // caster may take the pattern's float directions instead of converting
  // the doubles at every scan.
  virtual void cast_scan(const Vec3& origin_W_m, const Mat3& R_WS, const ScanPattern& pattern, double range_max_m,
                         RayHits* out) {
    cast(origin_W_m, R_WS, pattern.directions_S(), range_max_m, out);
  }

  // Casts after this see every obstacle at its pose at t_s (s, simulation
  // time; pose_at in core/geometry.hpp). Static worlds: nothing to do. A
  // caster whose geometry another object owns may leave the placing to that
  // owner (see BulletRayCaster).
  virtual void set_time(double t_s) = 0;

  virtual const char* name() const = 0;

  // A hint: the directions come in columns of rays_per_column (a scan
  // pattern's channels, column after column; the Lidar gives it), which a
  // packet caster may regroup. The hits stay in the directions' order and
  // are the same whatever the grouping.
  virtual void set_layout(int /*rays_per_column*/) {}
};

}  // namespace apfsim::sim
