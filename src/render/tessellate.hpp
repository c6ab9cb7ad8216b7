// World-frame triangle soups (for GL) and X-Y footprints (for plots) of the
// obstacles in WorldGeometry.
#pragma once

#include "core/geometry.hpp"

#include <vector>

namespace apfsim::render {

// Non-indexed triangles: positions[3k..3k+2] is triangle k, one normal per
// vertex (flat for boxes and meshes, smooth for cylinder sides and spheres).
struct TriangleSoup {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::size_t triangle_count() const { return positions.size() / 3; }
  void clear() {
    positions.clear();
    normals.clear();
  }
};

struct TessellationOptions {
  int cylinder_segments = 48;
  int sphere_stacks = 24;
  int sphere_slices = 48;
};

// Appends the shape in world coordinates. `edges`, if given, receives pairs
// of world points (feature edges: box edges, cylinder rims) for outlining.
// Fails on invalid sizes, non-finite poses or bad mesh indices.
Status tessellate_shape(const Shape& shape, const TessellationOptions& opt, TriangleSoup* out,
                        std::vector<Vec3>* edges = nullptr);

// Appends a mesh placed by X (flat normals). Fails on out-of-range indices
// or non-finite vertices.
Status append_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& X, TriangleSoup* out);

// Axis-aligned world bounding box of a shape. False if the shape is empty
// or not finite.
bool shape_world_aabb(const Shape& shape, Vec3* min_W, Vec3* max_W);

// Footprint in the world X-Y plane as polygons, each counter-clockwise;
// their union (non-zero winding) is the footprint. Box: convex hull of its
// projected corners (the rotated rectangle for a yaw-only pose); vertical
// cylinder and sphere: a circle polygon; other cylinders: hull of the
// tessellation; mesh: its projected triangles (handles non-convex meshes).
// Empty on invalid shapes.
std::vector<std::vector<Vec2>> shape_footprint_xy(const Shape& shape, int circle_segments = 96);

// Convex hull, counter-clockwise, no repeated end point.
std::vector<Vec2> convex_hull(std::vector<Vec2> pts);

// A simple quadrotor (body FLU frame, about 1.2 x 1.2 x 0.45 m like the
// paper's vehicle) used when a SceneSpec has no vehicle mesh.
TriangleMesh default_vehicle_mesh();

}  // namespace apfsim::render
