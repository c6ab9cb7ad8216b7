#include "sim/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::sim {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Region tests on the barycentric coordinates (Voronoi regions of the
  // vertices, edges and face).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

namespace {

double box_sd(const Vec3& p, const Vec3& half) {
  const Vec3 q = p.cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

double cylinder_sd(const Vec3& p, double r, double h) {
  const double dr = std::hypot(p.x(), p.y()) - r;
  const double dz = std::abs(p.z()) - 0.5 * h;
  const double outside = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
  return outside + std::min(std::max(dr, dz), 0.0);
}

bool ray_hits_triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) < 1e-14) return false;
  const double inv = 1.0 / det;
  const Vec3 tv = o - a;
  const double u = tv.dot(pv) * inv;
  if (u < 0 || u > 1) return false;
  const Vec3 qv = tv.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v < 0 || u + v > 1) return false;
  return e2.dot(qv) * inv > 0;
}

double mesh_sd(const TriangleMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  int crossings = 0;
  // An irrational-ish direction avoids hitting edges exactly.
  const Vec3 dir = Vec3(0.5773, 0.5774, 0.5775).normalized();
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices_m[t.x()].cast<double>();
    const Vec3 b = mesh.vertices_m[t.y()].cast<double>();
    const Vec3 c = mesh.vertices_m[t.z()].cast<double>();
    best = std::min(best, (closest_point_on_triangle(p, a, b, c) - p).squaredNorm());
    if (ray_hits_triangle(p, dir, a, b, c)) ++crossings;
  }
  const double d = std::sqrt(best);
  return (crossings % 2 == 1) ? -d : d;
}

// Signed distance from p_S (shape frame, m) to the shape's surface.
double distance_in_shape_frame_m(const Shape& shape, const Vec3& p) {
  switch (shape.kind) {
    case Shape::Kind::kBox:
      return box_sd(p, 0.5 * shape.box_size_m);
    case Shape::Kind::kCylinder:
      return cylinder_sd(p, shape.radius_m, shape.height_m);
    case Shape::Kind::kSphere:
      return p.norm() - shape.radius_m;
    case Shape::Kind::kMesh:
      return mesh_sd(shape.mesh, p);
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

double distance_to_shape_m(const Shape& shape, const Vec3& p_W_m) {
  return distance_in_shape_frame_m(shape, shape.X_WS.inverse() * p_W_m);
}

double distance_to_shape_m(const Shape& shape, const Vec3& p_W_m, double t_s) {
  // pose_at is X_WS itself for a static shape: the same value as above.
  return distance_in_shape_frame_m(shape, pose_at(shape, t_s).inverse() * p_W_m);
}

double distance_to_obstacles_m(const WorldGeometry& world, const Vec3& p_W_m, int* index) {
  return distance_to_obstacles_m(world, p_W_m, 0.0, index);
}

double distance_to_obstacles_m(const WorldGeometry& world, const Vec3& p_W_m, double t_s, int* index) {
  double best = std::numeric_limits<double>::infinity();
  int best_i = -1;
  for (size_t i = 0; i < world.obstacles.size(); ++i) {
    const double d = distance_to_shape_m(world.obstacles[i], p_W_m, t_s);
    if (d < best) {
      best = d;
      best_i = static_cast<int>(i);
    }
  }
  if (index) *index = best_i;
  return best;
}

namespace {
double bounding_radius_m(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox: return (0.5 * s.box_size_m).norm();
    case Shape::Kind::kCylinder: return std::hypot(s.radius_m, 0.5 * s.height_m);
    case Shape::Kind::kSphere: return s.radius_m;
    case Shape::Kind::kMesh: break;
  }
  double r2 = 0.0;
  for (const auto& v : s.mesh.vertices_m) r2 = std::max(r2, v.cast<double>().squaredNorm());
  return std::sqrt(r2);
}
}  // namespace

ClearanceIndex::ClearanceIndex(const WorldGeometry& world) : world_(&world) {
  radius_m_.reserve(world.obstacles.size());
  for (const Shape& s : world.obstacles) radius_m_.push_back(bounding_radius_m(s));
}

double ClearanceIndex::distance_m(const Vec3& p_W_m, double t_s, int* index) {
  const std::vector<Shape>& shapes = world_->obstacles;
  const int n = static_cast<int>(shapes.size());
  double bound = std::numeric_limits<double>::infinity();
  double d_last = 0.0;
  if (last_ >= 0 && last_ < n) {
    d_last = distance_to_shape_m(shapes[static_cast<size_t>(last_)], p_W_m, t_s);
    bound = d_last;
  }
  double best = std::numeric_limits<double>::infinity();
  int best_i = -1;
  for (int i = 0; i < n; ++i) {
    const Shape& s = shapes[static_cast<size_t>(i)];
    double d;
    if (i == last_) {
      d = d_last;
    } else {
      // |p - c| - r <= the distance (also inside, where it is negative);
      // a margin of 1e-9 relative covers the rounding of the bound.
      const double lower = (p_W_m - pose_at(s, t_s).translation()).norm() - radius_m_[static_cast<size_t>(i)];
      if (lower > bound + 1e-9 * (1.0 + std::abs(bound))) continue;
      d = distance_to_shape_m(s, p_W_m, t_s);
    }
    if (d < best) {
      best = d;
      best_i = i;
    }
    bound = std::min(bound, d);
  }
  last_ = best_i;
  if (index) *index = best_i;
  return best;
}

}  // namespace apfsim::sim
