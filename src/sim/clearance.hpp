// Exact distances from a point to obstacle surfaces (plain Eigen), for the
// min_clearance metric and for checking that starts/waypoints are not inside
// obstacles. Signed for primitives (negative inside); meshes give the
// unsigned distance to the nearest triangle (and `inside` by ray parity when
// the mesh is closed).
#pragma once

#include "core/geometry.hpp"

#include <vector>

namespace apfsim::sim {

// Signed distance from p_W to the surface of a shape (m) at its pose X_WS
// (a moving shape at its start). For meshes, the distance is negative when
// the point is inside a closed mesh.
double distance_to_shape_m(const Shape& shape, const Vec3& p_W_m);
// The same with the shape at pose_at(shape, t_s) (s).
double distance_to_shape_m(const Shape& shape, const Vec3& p_W_m, double t_s);

// Minimum over all obstacles (ground excluded), each at its pose at t_s
// (pose_at; static ones where they are); +inf with no obstacles. `index`
// (optional) receives the nearest obstacle index (-1 with none).
double distance_to_obstacles_m(const WorldGeometry& world, const Vec3& p_W_m, double t_s, int* index = nullptr);
// At t = 0.
double distance_to_obstacles_m(const WorldGeometry& world, const Vec3& p_W_m, int* index = nullptr);

// distance_to_obstacles_m for many queries of one world (the run loop's
// clearance every tick): each shape's bounding sphere (centre at its frame
// origin, radius over its surface) gives a lower bound |p - centre| - radius
// on its distance, and a shape whose bound exceeds a distance already found
// (the last query's nearest shape is tried first) is not computed. The value
// and the index are exactly distance_to_obstacles_m's, ties included: a
// skipped shape is surely farther than the minimum.
class ClearanceIndex {
 public:
  // world must outlive the index (it keeps a pointer; a temporary is refused).
  explicit ClearanceIndex(const WorldGeometry& world);
  explicit ClearanceIndex(WorldGeometry&&) = delete;
  double distance_m(const Vec3& p_W_m, double t_s, int* index = nullptr);

 private:
  const WorldGeometry* world_;
  std::vector<double> radius_m_;  // bounding sphere about each shape's frame origin
  int last_ = -1;                 // the previous query's nearest shape
};

// Closest point on triangle (a, b, c) to p.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace apfsim::sim
