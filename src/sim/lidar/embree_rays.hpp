// A scan's rays made ready for Embree, all in one pass before any is cast
// (prepare) or packet by packet (prepare_ray, the same arithmetic):
// world directions in float, and each ray's tfar, which is the range limit
// or where the ray meets the ground. The ground is not in Embree's BVH (as a
// 2 km quad it was the root of every ray's traversal): a ray meets the plane
// z = z_g in closed form and Embree is asked only for obstacles nearer.
#pragma once

#include "core/simd.hpp"
#include "sim/lidar/ray_caster.hpp"
#include "sim/lidar/scan_pattern.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace apfsim::sim::embree_rays {

// The ground plane and its square, in the scene's float frame [m].
struct GroundPlane {
  bool on = false;
  float z = 0.0f;
  float x_lo = 0.0f, x_hi = 0.0f, y_lo = 0.0f, y_hi = 0.0f;
};

// One scan's rays in the scene frame [m, unit directions].
struct RaySoA {
  std::vector<float> dx, dy, dz, tfar;
};

// What prepare needs of a scan: the sensor's rotation and origin in float,
// the range limit [m] and the ground.
struct RayFrame {
  float r00, r01, r02, r10, r11, r12, r20, r21, r22;  // R_WS
  float ox, oy, oz;                                   // origin [m]
  float t_max;                                        // range limit [m]
  GroundPlane ground;
};
RayFrame ray_frame(const Eigen::Matrix3f& R_WS, float ox, float oy, float oz, float t_max, const GroundPlane& ground);

// One ray as prepare makes it: the world direction, tfar, and whether the
// ray meets the ground at tfar.
struct PreparedRay {
  float dx, dy, dz, tfar;
  bool ground;
};
APFSIM_INLINE_ALWAYS PreparedRay prepare_ray(const RayFrame& f, float x, float y, float z) {
  const float wx = f.r00 * x + (f.r01 * y + f.r02 * z);
  const float wy = f.r10 * x + (f.r11 * y + f.r12 * z);
  const float wz = f.r20 * x + (f.r21 * y + f.r22 * z);
  const GroundPlane& g = f.ground;
  const float t = (g.z - f.oz) / wz;
  const float hx = f.ox + t * wx;
  const float hy = f.oy + t * wy;
  const bool ground = g.on & (wz != 0.0f) & (t >= 0.0f) & (t <= f.t_max) & (hx >= g.x_lo) & (hx <= g.x_hi) &
                      (hy >= g.y_lo) & (hy <= g.y_hi);
  return {wx, wy, wz, ground ? t : f.t_max, ground};
}

// A box that every hit a scene can report lies in, for skipping the
// packets that cannot reach it: the scene's bounds grown by a margin
// (cull_box) [m, scene frame]. An empty scene has an empty box.
struct CullBox {
  bool empty = true;
  float lo[3] = {0.0f, 0.0f, 0.0f}, hi[3] = {0.0f, 0.0f, 0.0f};
  bool contains(float x, float y, float z) const {
    return !empty && x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1] && z >= lo[2] && z <= hi[2];
  }
};
// The bounds lo..hi (Embree's rtcGetSceneBounds; lo > hi on an axis: an
// empty scene) grown by 1 mm plus 1e-5 of the largest of |lo|, |hi|,
// |origin| and t_max on every side. Embree reports a hit at t <= tfar only
// where the ray, in its float arithmetic, meets a primitive inside the
// bounds; the exact ray o + t d there lies within its rounding (about 1e-7
// of those magnitudes) of the bounds, far inside the margin.
CullBox cull_box(const float lo[3], const float hi[3], const float origin[3], float t_max);
// Whether the segment o + t d, t in [0, tfar] (float o, d and tfar as
// Embree takes them), can meet the box: false only if it surely does not.
// A slab test in float; its rounding (relative 1e-7 of t) is far inside the
// box's margin, and a NaN (d = 0 on a slab's face) leaves the axis open.
APFSIM_INLINE_ALWAYS bool segment_may_meet(const CullBox& b, float ox, float oy, float oz, float dx, float dy,
                                           float dz, float tfar) {
  const float o[3] = {ox, oy, oz}, d[3] = {dx, dy, dz};
  float t0 = 0.0f, t1 = tfar;
  for (int a = 0; a < 3; ++a) {
    const float inv = 1.0f / d[a];
    const float u = (b.lo[a] - o[a]) * inv, v = (b.hi[a] - o[a]) * inv;
    t0 = std::max(t0, std::min(u, v));
    t1 = std::min(t1, std::max(u, v));
  }
  return !b.empty && t0 <= t1;
}

// Every ray's world direction R_WS * d_S and tfar into *rays, and *out
// (resized) to the ground hit or a miss: an obstacle hit nearer than tfar
// overwrites it. The direction is summed as Eigen sums a 3x3 float product,
// r0 d0 + (r1 d1 + r2 d2) (its unrolled reduction splits three terms as
// 1 + 2; test EmbreeGround.RangeIsTheClosedFormOfEigensFloatDirection...).
// A ray meets the ground at t = (z_g - o_z) / d_z if t is in [0, t_max] and
// the point's x, y lie within the square.
void prepare(const DirectionsF& dirs_S, const Eigen::Matrix3f& R_WS, float ox, float oy, float oz, float t_max,
             const GroundPlane& ground, RaySoA* rays, RayHits* out);

}  // namespace apfsim::sim::embree_rays
