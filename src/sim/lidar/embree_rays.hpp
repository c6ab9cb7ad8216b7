// A scan's rays made ready for Embree, all in one pass before any is cast:
// world directions in float, and each ray's tfar, which is the range limit
// or where the ray meets the ground. The ground is not in Embree's BVH (as a
// 2 km quad it was the root of every ray's traversal): a ray meets the plane
// z = z_g in closed form and Embree is asked only for obstacles nearer.
#pragma once

#include "sim/lidar/ray_caster.hpp"
#include "sim/lidar/scan_pattern.hpp"

#include <Eigen/Core>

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
