// Internal to apfsim_render: the triangles of a SceneSpec, tessellated in
// the world frame once per render, ready for the GL passes.
#pragma once

#include "render/scene.hpp"
#include "render/tessellate.hpp"

#include <cstddef>
#include <vector>

namespace apfsim::render::detail {

// One obstacle's triangles inside SceneGeometry::obstacles, and its colour.
struct SoupRange {
  std::size_t first = 0, count = 0;
  Rgba color;
};

struct SceneGeometry {
  TriangleSoup obstacles;             // all obstacles, one range each
  std::vector<SoupRange> ranges;      // same order as world.obstacles
  std::vector<Vec3> edges;            // outline segment pairs (when draw_edges)
  std::vector<TriangleSoup> vehicles;  // one per finite pose; the last is the final pose
};

// Tessellates the obstacles (with their feature edges if `with_edges`) and
// places the vehicle mesh (default_vehicle_mesh() if none) at every finite
// pose. Messages start "render_scene: obstacle i (source): " or
// "render_scene: vehicle mesh: ".
Status build_scene_geometry(const SceneSpec& spec, bool with_edges, SceneGeometry* out);

}  // namespace apfsim::render::detail
