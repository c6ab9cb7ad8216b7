// Test-only third oracle: every ray against every shape of a WorldGeometry,
// closed form in double (slab boxes, quadratic spheres/cylinders,
// Moller-Trumbore triangles, plane z = 0 for the ground), each shape at
// pose_at(shape, t) for the time t last set. Slow and simple.
#pragma once

#include "core/geometry.hpp"
#include "sim/lidar/ray_caster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apfsim::testing {

namespace brute {

constexpr double kInf = std::numeric_limits<double>::infinity();

inline double box(const Vec3& o, const Vec3& d, const Vec3& h) {
  double t0 = 0.0, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(o[k]) > h[k]) return kInf;
      continue;
    }
    double a = (-h[k] - o[k]) / d[k], b = (h[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return kInf;
  }
  return t0;
}

inline double sphere(const Vec3& o, const Vec3& d, double r) {
  const double b = o.dot(d), c = o.squaredNorm() - r * r, disc = b * b - c;
  if (disc < 0.0) return kInf;
  const double s = std::sqrt(disc);
  if (-b - s >= 0.0) return -b - s;
  return -b + s >= 0.0 ? -b + s : kInf;
}

inline double cylinder(const Vec3& o, const Vec3& d, double r, double h) {
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0.0) {
    const double b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      for (double t : {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a}) {
        if (t >= 0.0 && std::abs(o.z() + t * d.z()) <= h) best = std::min(best, t);
      }
    }
  }
  if (d.z() != 0.0) {
    for (double zc : {-h, h}) {
      const double t = (zc - o.z()) / d.z();
      const Vec3 p = o + t * d;
      if (t >= 0.0 && p.x() * p.x() + p.y() * p.y() <= r * r) best = std::min(best, t);
    }
  }
  return best;
}

inline double triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-18) return kInf;
  const Vec3 s = o - a;
  const double u = s.dot(p) / det;
  if (u < 0.0 || u > 1.0) return kInf;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return kInf;
  const double t = e2.dot(q) / det;
  return t >= 0.0 ? t : kInf;
}

}  // namespace brute

class BruteForceCaster final : public sim::RayCaster {
 public:
  explicit BruteForceCaster(const WorldGeometry& g) : g_(g) {
    // Bounding sphere (about the local origin) of each mesh, to skip it fast.
    for (const auto& s : g_.obstacles) {
      double r = 0.0;
      for (const auto& v : s.mesh.vertices_m) r = std::max(r, v.cast<double>().norm());
      mesh_radius_.push_back(r * (1.0 + 1e-6) + 1e-6);
    }
  }
  void cast(const Vec3& o_W, const Mat3& R_WS, const std::vector<Vec3>& dirs_S, double range_max_m,
            sim::RayHits* out) override {
    out->range_m.assign(dirs_S.size(), std::numeric_limits<float>::infinity());
    out->object.assign(dirs_S.size(), sim::kNoHit);
    for (size_t i = 0; i < dirs_S.size(); ++i) {
      const Vec3 d_W = R_WS * dirs_S[i];
      double best = range_max_m;
      int obj = sim::kNoHit;
      if (g_.ground && d_W.z() < 0.0 && o_W.z() >= 0.0) {
        const double t = -o_W.z() / d_W.z();
        const Vec3 p = o_W + t * d_W;
        if (t <= best && std::abs(p.x()) <= 1000.0 && std::abs(p.y()) <= 1000.0) {
          best = t;
          obj = sim::kHitGround;
        }
      }
      for (size_t k = 0; k < g_.obstacles.size(); ++k) {
        const Shape& s = g_.obstacles[k];
        const Eigen::Isometry3d inv = pose_at(s, t_s_).inverse();
        const Vec3 o = inv * o_W, d = inv.linear() * d_W;
        double t = brute::kInf;
        switch (s.kind) {
          case Shape::Kind::kBox: t = brute::box(o, d, 0.5 * s.box_size_m); break;
          case Shape::Kind::kSphere: t = brute::sphere(o, d, s.radius_m); break;
          case Shape::Kind::kCylinder: t = brute::cylinder(o, d, s.radius_m, 0.5 * s.height_m); break;
          case Shape::Kind::kMesh:
            if (brute::sphere(o, d, mesh_radius_[k]) == brute::kInf && o.norm() > mesh_radius_[k]) break;
            for (const auto& tr : s.mesh.triangles) {
              t = std::min(t, brute::triangle(o, d, s.mesh.vertices_m[static_cast<size_t>(tr.x())].cast<double>(),
                                              s.mesh.vertices_m[static_cast<size_t>(tr.y())].cast<double>(),
                                              s.mesh.vertices_m[static_cast<size_t>(tr.z())].cast<double>()));
            }
            break;
        }
        if (t <= best) {
          best = t;
          obj = static_cast<int>(k);
        }
      }
      if (obj != sim::kNoHit) {
        out->range_m[i] = static_cast<float>(best);
        out->object[i] = obj;
      }
    }
  }
  // Every shape at pose_at(shape, t_s) from now on.
  void set_time(double t_s) override { t_s_ = t_s; }
  const char* name() const override { return "brute-force"; }

 private:
  WorldGeometry g_;
  double t_s_ = 0.0;
  std::vector<double> mesh_radius_;
};

}  // namespace apfsim::testing
