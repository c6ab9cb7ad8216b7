#include "sim/lidar/embree_rays.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::sim::embree_rays {

namespace {

// prepare's loop on plain restrict pointers: the form the compiler
// vectorizes.
void ray_pass(size_t n, const float* __restrict sx, const float* __restrict sy, const float* __restrict sz,
              float* __restrict dx, float* __restrict dy, float* __restrict dz, float* __restrict tfar,
              float* __restrict range, int* __restrict object, const RayFrame& f) {
  const float inf = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const PreparedRay r = prepare_ray(f, sx[i], sy[i], sz[i]);
    dx[i] = r.dx;
    dy[i] = r.dy;
    dz[i] = r.dz;
    tfar[i] = r.tfar;
    range[i] = r.ground ? r.tfar : inf;
    object[i] = r.ground ? kHitGround : kNoHit;
  }
}

}  // namespace

CullBox cull_box(const float lo[3], const float hi[3], const float origin[3], float t_max) {
  CullBox b;
  float scale = t_max;
  for (int a = 0; a < 3; ++a) {
    if (!(lo[a] <= hi[a])) return b;  // empty (or NaN) bounds
    scale = std::max({scale, std::abs(lo[a]), std::abs(hi[a]), std::abs(origin[a])});
  }
  const float margin = 1e-3f + 1e-5f * scale;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = lo[a] - margin;
    b.hi[a] = hi[a] + margin;
  }
  b.empty = false;
  return b;
}

RayFrame ray_frame(const Eigen::Matrix3f& R, float ox, float oy, float oz, float t_max, const GroundPlane& ground) {
  return {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2), ox, oy, oz, t_max, ground};
}

void prepare(const DirectionsF& dirs_S, const Eigen::Matrix3f& R_WS, float ox, float oy, float oz, float t_max,
             const GroundPlane& ground, RaySoA* rays, RayHits* out) {
  const size_t n = dirs_S.x.size();
  rays->dx.resize(n);
  rays->dy.resize(n);
  rays->dz.resize(n);
  rays->tfar.resize(n);
  out->range_m.resize(n);
  out->object.resize(n);
  ray_pass(n, dirs_S.x.data(), dirs_S.y.data(), dirs_S.z.data(), rays->dx.data(), rays->dy.data(), rays->dz.data(),
           rays->tfar.data(), out->range_m.data(), out->object.data(), ray_frame(R_WS, ox, oy, oz, t_max, ground));
}

}  // namespace apfsim::sim::embree_rays
