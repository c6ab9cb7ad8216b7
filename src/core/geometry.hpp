// World geometry as plain data: what the physics, the LiDAR, the renderer and
// the clearance metric all agree on. Eigen only.
#pragma once

#include "core/motion.hpp"
#include "core/types.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace apfsim {

// Indexed triangle mesh in some local frame, metres.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices_m;
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside
  bool empty() const { return triangles.empty(); }
};

// A rigid obstacle: one primitive or one mesh with its pose in the world.
// Primitives are centred on their local origin; the cylinder axis is local z.
// A moving obstacle's X_WS is its pose at the start (see pose_at).
struct Shape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Vec3 box_size_m = Vec3::Ones();  // full extents (box)
  double radius_m = 0.5;           // cylinder, sphere
  double height_m = 1.0;           // cylinder
  TriangleMesh mesh;               // mesh, in local frame, already scaled
  std::string source;              // mesh file, for messages and re-rendering
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  // shape frame in world (at the start)
  ObstacleMotion motion;           // static unless set: then X_WS's translation is the start
};

// The shape's pose in the world at t_s: X_WS with its translation moved to
// position_at(motion, X_WS.translation(), t_s); the rotation never changes.
// Exactly X_WS for a shape that is not moving().
inline Eigen::Isometry3d pose_at(const Shape& shape, double t_s) {
  if (!shape.motion.moving()) return shape.X_WS;
  Eigen::Isometry3d X = shape.X_WS;
  X.translation() = position_at(shape.motion, shape.X_WS.translation(), t_s);
  return X;
}

// The pose of a frame at xyz_m with roll-pitch-yaw rpy_rad (URDF/scenario
// convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
inline Eigen::Isometry3d pose_from_xyz_rpy(const Vec3& xyz_m, const Vec3& rpy_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy_rad.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy_rad.y(), Vec3::UnitY()) *
                Eigen::AngleAxisd(rpy_rad.x(), Vec3::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz_m;
  return X;
}

struct WorldGeometry {
  bool ground = true;  // plane z = 0
  // The ground is 2 km square (x and y within 1000 m of this centre): the
  // grid point of the start (grid_origin_W_m), so that a mission far from the
  // world's origin has its ground too. z is ignored.
  Vec3 ground_centre_W_m = Vec3::Zero();
  std::vector<Shape> obstacles;
};

// The floating origin's grid (sim::PhysicsWorld; the Embree LiDAR's frame):
// the point of the 256 m grid nearest p (per axis). Multiples of 256 m are
// exact in float up to 2^32 m, so moving a float coordinate by one is exact.
constexpr double kOriginGrid_m = 256.0;
inline Vec3 grid_origin_W_m(const Vec3& p_W_m) {
  return Vec3(kOriginGrid_m * std::round(p_W_m.x() / kOriginGrid_m), kOriginGrid_m * std::round(p_W_m.y() / kOriginGrid_m),
              kOriginGrid_m * std::round(p_W_m.z() / kOriginGrid_m));
}

// True if any obstacle's motion is moving().
inline bool has_moving_obstacles(const WorldGeometry& world) {
  return std::any_of(world.obstacles.begin(), world.obstacles.end(),
                     [](const Shape& s) { return s.motion.moving(); });
}

// An obstacle as perception reports it (one cluster of LiDAR points).
struct PerceivedObstacle {
  Vec3 centroid_W_m = Vec3::Zero();  // the paper's C_i
  Vec3 nearest_W_m = Vec3::Zero();   // cluster point nearest to the sensor
  Vec3 min_W_m = Vec3::Zero();       // axis-aligned bounding box
  Vec3 max_W_m = Vec3::Zero();
  int points = 0;
  // From the cluster tracker (perception/tracking.hpp): the track this
  // cluster updated (-1: untracked) and its estimated velocity.
  int track = -1;
  Vec3 velocity_W_mps = Vec3::Zero();
};

}  // namespace apfsim
