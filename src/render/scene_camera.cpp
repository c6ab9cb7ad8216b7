// Camera framing: auto_camera(), the elevated oblique view that keeps every
// obstacle, line and vehicle pose of a scene in the picture.
#include "render/scene.hpp"

#include "render/scene_bounds.hpp"
#include "render/tessellate.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace apfsim::render {
namespace {

using detail::Bounds;
using detail::corners;

constexpr double kAutoAzimuthDeg = -112.0;   // eye direction from target, about +z, from +x
constexpr double kAutoElevationDeg = 36.0;   // above the horizon
constexpr double kAutoFovDeg = 40.0;

// Points the auto camera must keep in view: each obstacle's box corners,
// (subsampled) line points, vehicle boxes.
std::vector<Vec3> framing_points(const SceneSpec& spec) {
  std::vector<Vec3> pts;
  for (const Shape& sh : spec.world.obstacles) {
    Vec3 lo, hi;
    if (shape_world_aabb(sh, &lo, &hi)) {
      for (const Vec3& c : corners(lo, hi)) pts.push_back(c);
    }
  }
  for (const Polyline3& l : spec.lines) {
    const std::size_t stride = std::max<std::size_t>(1, l.points.size() / 256);
    for (std::size_t i = 0; i < l.points.size(); i += stride) {
      if (l.points[i].allFinite()) pts.push_back(l.points[i]);
    }
    if (!l.points.empty() && l.points.back().allFinite()) pts.push_back(l.points.back());
  }
  const double r = detail::vehicle_radius(spec);
  const std::size_t stride = std::max<std::size_t>(1, spec.vehicle_poses.size() / 64);
  for (std::size_t i = 0; i < spec.vehicle_poses.size(); ++i) {
    if (i % stride != 0 && i + 1 != spec.vehicle_poses.size()) continue;
    const auto& X = spec.vehicle_poses[i];
    if (!X.matrix().allFinite()) continue;
    for (const Vec3& c : corners(X.translation() - Vec3::Constant(r), X.translation() + Vec3::Constant(r))) {
      pts.push_back(c);
    }
  }
  return pts;
}

// Box of the framing points (down to the ground if there is one). Never
// less than a small box (single point, flat scene): then the enlarged box's
// corners join `pts`, since the box itself is what must be in view.
void framed_box(const SceneSpec& spec, std::vector<Vec3>* pts, Vec3* lo_out, Vec3* hi_out) {
  Bounds bb;
  for (const Vec3& p : *pts) bb.add(p);
  Vec3 lo = bb.lo, hi = bb.hi;
  if (!bb.valid()) {
    lo = Vec3(-5, -5, 0);
    hi = Vec3(5, 5, 1);
  }
  if (spec.world.ground) lo.z() = std::min(lo.z(), 0.0);
  const Vec3 ext = hi - lo;
  const double min_ext = std::max(2.0, 0.05 * ext.maxCoeff());
  bool enlarged = !bb.valid();
  for (int i = 0; i < 3; ++i) {
    if (ext[i] < min_ext) {
      const double c = 0.5 * (lo[i] + hi[i]);
      lo[i] = c - 0.5 * min_ext;
      hi[i] = c + 0.5 * min_ext;
      enlarged = true;
    }
  }
  if (enlarged) {
    for (const Vec3& c : corners(lo, hi)) pts->push_back(c);
  }
  *lo_out = lo;
  *hi_out = hi;
}

// View axes: forward f (along -dir), side s, up u.
struct ViewBasis {
  Vec3 f, s, u;
};

// Distance along -f from `target` at which every point is inside the
// frustum (with a 10% margin).
double fit_distance(const std::vector<Vec3>& pts, const Vec3& target, const ViewBasis& b, double tan_h,
                    double tan_v) {
  const double margin = 0.9;
  double dist = 1e-3;
  for (const Vec3& p : pts) {
    const Vec3 d = p - target;
    const double x = d.dot(b.s), y = d.dot(b.u), z = d.dot(b.f);
    dist = std::max(dist, std::abs(x) / (tan_h * margin) - z);
    dist = std::max(dist, std::abs(y) / (tan_v * margin) - z);
  }
  return dist;
}

// Moves `target` so the projected box of the points is centred on the
// image; false when no point is in front of the camera.
bool recentre(const std::vector<Vec3>& pts, const ViewBasis& b, double dist, Vec3* target) {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const Vec3& p : pts) {
    const Vec3 d = p - *target;
    const double depth = dist + d.dot(b.f);
    if (depth <= 1e-9) continue;
    const double nx = d.dot(b.s) / depth, ny = d.dot(b.u) / depth;
    xmin = std::min(xmin, nx);
    xmax = std::max(xmax, nx);
    ymin = std::min(ymin, ny);
    ymax = std::max(ymax, ny);
  }
  if (xmin > xmax) return false;
  *target += b.s * (0.5 * (xmin + xmax) * dist) + b.u * (0.5 * (ymin + ymax) * dist);
  return true;
}

}  // namespace

Camera auto_camera(const SceneSpec& spec, double aspect) {
  if (!(aspect > 0.0) || !std::isfinite(aspect)) aspect = 4.0 / 3.0;
  std::vector<Vec3> pts = framing_points(spec);
  Vec3 lo, hi;
  framed_box(spec, &pts, &lo, &hi);
  const double az = kAutoAzimuthDeg * kPi / 180.0, el = kAutoElevationDeg * kPi / 180.0;
  const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  ViewBasis b;
  b.f = -dir;
  b.s = b.f.cross(Vec3::UnitZ()).normalized();
  b.u = b.s.cross(b.f);
  const double tan_v = std::tan(0.5 * kAutoFovDeg * kPi / 180.0);
  const double tan_h = tan_v * aspect;
  Vec3 target = 0.5 * (lo + hi);
  double dist = 1.0;
  for (int iter = 0; iter < 4; ++iter) {
    dist = fit_distance(pts, target, b, tan_h, tan_v);
    if (!recentre(pts, b, dist, &target)) break;
  }
  Camera cam;
  cam.target = target;
  cam.eye = target + dist * dir;
  cam.up = Vec3::UnitZ();
  cam.fov_y_deg = kAutoFovDeg;
  return cam;
}

}  // namespace apfsim::render
