#include "sim/lidar/embree_rays.hpp"

#include <limits>

namespace apfsim::sim::embree_rays {

namespace {

// prepare's loop, branch-free on plain restrict pointers and scalars: the
// form the compiler vectorizes.
void ray_pass(size_t n, const float* __restrict sx, const float* __restrict sy, const float* __restrict sz,
              float* __restrict dx, float* __restrict dy, float* __restrict dz, float* __restrict tfar,
              float* __restrict range, int* __restrict object, const Eigen::Matrix3f& R, const GroundPlane& g,
              float ox, float oy, float oz, float t_max) {
  const float r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2);
  const float r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const float r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const bool on = g.on;
  const float gz = g.z, x_lo = g.x_lo, x_hi = g.x_hi, y_lo = g.y_lo, y_hi = g.y_hi;
  const float inf = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const float x = sx[i], y = sy[i], z = sz[i];
    const float wx = r00 * x + (r01 * y + r02 * z);
    const float wy = r10 * x + (r11 * y + r12 * z);
    const float wz = r20 * x + (r21 * y + r22 * z);
    const float t = (gz - oz) / wz;
    const float hx = ox + t * wx;
    const float hy = oy + t * wy;
    const bool ground = on & (wz != 0.0f) & (t >= 0.0f) & (t <= t_max) & (hx >= x_lo) & (hx <= x_hi) & (hy >= y_lo) &
                        (hy <= y_hi);
    dx[i] = wx;
    dy[i] = wy;
    dz[i] = wz;
    tfar[i] = ground ? t : t_max;
    range[i] = ground ? t : inf;
    object[i] = ground ? kHitGround : kNoHit;
  }
}

}  // namespace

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
           rays->tfar.data(), out->range_m.data(), out->object.data(), R_WS, ground, ox, oy, oz, t_max);
}

}  // namespace apfsim::sim::embree_rays
