// Extents of a scene: scene_bounds(), the ground grid and its spacing.
#include "render/scene_bounds.hpp"

#include "render/tessellate.hpp"

#include <algorithm>
#include <cmath>

namespace apfsim::render {
namespace detail {

double mesh_radius(const TriangleMesh& m) {
  double r = 0.0;
  for (const auto& v : m.vertices_m) {
    if (v.allFinite()) r = std::max(r, static_cast<double>(v.norm()));
  }
  return r;
}

double vehicle_radius(const SceneSpec& spec) {
  return spec.vehicle_mesh.empty() ? 0.65 : mesh_radius(spec.vehicle_mesh);
}

std::array<Vec3, 8> corners(const Vec3& lo, const Vec3& hi) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) c[static_cast<std::size_t>(i)] = Vec3((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  return c;
}

Grid make_grid(const SceneSpec& spec) {
  Grid g;
  Vec3 lo, hi;
  if (!scene_bounds(spec, false, &lo, &hi)) {
    lo = Vec3(-5, -5, 0);
    hi = Vec3(5, 5, 1);
  }
  const double ext = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  const double margin = std::max(3.0, 0.15 * ext);
  ground_grid_spacing(ext + 2 * margin, &g.minor, &g.major);
  g.x0 = std::floor((lo.x() - margin) / g.major) * g.major;
  g.x1 = std::ceil((hi.x() + margin) / g.major) * g.major;
  g.y0 = std::floor((lo.y() - margin) / g.major) * g.major;
  g.y1 = std::ceil((hi.y() + margin) / g.major) * g.major;
  return g;
}

}  // namespace detail

void ground_grid_spacing(double extent_m, double* minor_m, double* major_m) {
  double mi = 1.0, ma = 5.0;
  if (!(extent_m <= 60.0)) {  // also NaN
    mi = 1.0;
    ma = 10.0;
  }
  if (extent_m > 150.0) {
    mi = 10.0;
    ma = 50.0;
  }
  if (extent_m > 1500.0) {
    mi = 100.0;
    ma = 500.0;
  }
  if (!std::isfinite(extent_m)) {
    mi = 1.0;
    ma = 5.0;
  }
  if (minor_m) *minor_m = mi;
  if (major_m) *major_m = ma;
}

bool scene_bounds(const SceneSpec& spec, bool include_points, Vec3* min_W, Vec3* max_W) {
  detail::Bounds b;
  for (const Shape& s : spec.world.obstacles) {
    Vec3 lo, hi;
    if (shape_world_aabb(s, &lo, &hi)) {
      b.add(lo);
      b.add(hi);
    }
  }
  for (const Polyline3& l : spec.lines) {
    for (const Vec3& p : l.points) b.add(p);
  }
  if (!spec.vehicle_poses.empty()) {
    const double r = detail::vehicle_radius(spec);
    for (const auto& X : spec.vehicle_poses) {
      if (!X.matrix().allFinite()) continue;
      b.add(X.translation() - Vec3::Constant(r));
      b.add(X.translation() + Vec3::Constant(r));
    }
  }
  if (include_points) {
    for (const Vec3& p : spec.points) b.add(p);
  }
  if (!b.valid()) return false;
  if (min_W) *min_W = b.lo;
  if (max_W) *max_W = b.hi;
  return true;
}

}  // namespace apfsim::render
