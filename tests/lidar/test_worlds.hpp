// Test and benchmark worlds for the LiDAR and perception tests (header-only;
// also included by tests/perception).
#pragma once

#include "core/geometry.hpp"
#include "sim/bullet_geometry.hpp"

#include <btBulletCollisionCommon.h>

#include <cmath>
#include <memory>
#include <random>

namespace apfsim::testing {

// Closed torus in its local frame (axis z): major radius R, minor radius r.
inline TriangleMesh make_torus(double R, double r, int major_segments, int minor_segments) {
  TriangleMesh m;
  for (int i = 0; i < major_segments; ++i) {
    const double u = 2.0 * kPi * i / major_segments;
    for (int j = 0; j < minor_segments; ++j) {
      const double v = 2.0 * kPi * j / minor_segments;
      const double rho = R + r * std::cos(v);
      m.vertices_m.emplace_back(static_cast<float>(rho * std::cos(u)), static_cast<float>(rho * std::sin(u)),
                                static_cast<float>(r * std::sin(v)));
    }
  }
  auto id = [&](int i, int j) { return (i % major_segments) * minor_segments + (j % minor_segments); };
  for (int i = 0; i < major_segments; ++i) {
    for (int j = 0; j < minor_segments; ++j) {
      m.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  return m;
}

inline Eigen::Isometry3d pose(const Vec3& t, double yaw = 0.0, double pitch = 0.0, double roll = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                Eigen::AngleAxisd(roll, Vec3::UnitX()))
                   .toRotationMatrix();
  X.translation() = t;
  return X;
}

inline Shape box(const Vec3& size, const Eigen::Isometry3d& X) {
  Shape s;
  s.kind = Shape::Kind::kBox;
  s.box_size_m = size;
  s.X_WS = X;
  return s;
}
inline Shape cylinder(double radius, double height, const Eigen::Isometry3d& X) {
  Shape s;
  s.kind = Shape::Kind::kCylinder;
  s.radius_m = radius;
  s.height_m = height;
  s.X_WS = X;
  return s;
}
inline Shape sphere(double radius, const Eigen::Isometry3d& X) {
  Shape s;
  s.kind = Shape::Kind::kSphere;
  s.radius_m = radius;
  s.X_WS = X;
  return s;
}
inline Shape mesh(TriangleMesh m, const Eigen::Isometry3d& X) {
  Shape s;
  s.kind = Shape::Kind::kMesh;
  s.mesh = std::move(m);
  s.source = "procedural torus";
  s.X_WS = X;
  return s;
}

// 32 obstacles around the origin (2..45 m): boxes, cylinders and spheres,
// many rotated (tilted cylinders and boxes), and one torus mesh (1152
// triangles); ground plane on. Deterministic for a seed.
inline WorldGeometry mixed_world(std::uint64_t seed = 7, int obstacles = 32) {
  WorldGeometry w;
  w.ground = true;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  w.obstacles.push_back(mesh(make_torus(2.0, 0.6, 48, 12), pose(Vec3(9.0, -6.0, 3.0), 0.3, 0.9, 0.2)));
  for (int i = 1; i < obstacles; ++i) {
    const double ang = 2.0 * kPi * (i + 0.37 * U(rng)) / obstacles;
    const double dist = 4.0 + 36.0 * U(rng);
    const Vec3 c(dist * std::cos(ang), dist * std::sin(ang), 0.0);
    const double yaw = 2.0 * kPi * U(rng);
    const double tilt = U(rng) < 0.4 ? 0.6 * (U(rng) - 0.5) : 0.0;
    switch (i % 3) {
      case 0: {
        const Vec3 size(0.5 + 3.0 * U(rng), 0.5 + 3.0 * U(rng), 1.0 + 6.0 * U(rng));
        w.obstacles.push_back(box(size, pose(c + Vec3(0, 0, 0.5 * size.z() + 0.2 * U(rng)), yaw, tilt, 0.0)));
        break;
      }
      case 1: {
        const double r = 0.2 + 1.3 * U(rng), h = 1.0 + 8.0 * U(rng);
        w.obstacles.push_back(cylinder(r, h, pose(c + Vec3(0, 0, 0.5 * h), yaw, tilt, 0.0)));
        break;
      }
      default: {
        const double r = 0.3 + 1.7 * U(rng);
        w.obstacles.push_back(sphere(r, pose(c + Vec3(0, 0, r + 3.0 * U(rng)))));
        break;
      }
    }
  }
  return w;
}

// A btCollisionWorld holding a WorldGeometry (the Bullet reference).
struct BulletWorld {
  explicit BulletWorld(const WorldGeometry& g)
      : dispatcher(&config), world(&dispatcher, &broadphase, &config), statics(g, &world) {
    world.updateAabbs();
  }
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher;
  btDbvtBroadphase broadphase;
  btCollisionWorld world;
  sim::BulletStaticGeometry statics;
};

}  // namespace apfsim::testing
