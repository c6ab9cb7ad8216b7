// Tessellation of a scene's obstacles and vehicle poses (scene_geometry.hpp).
#include "render/scene_geometry.hpp"

#include <string>
#include <utility>

namespace apfsim::render {

Rgba default_obstacle_color(Shape::Kind k) {
  switch (k) {
    case Shape::Kind::kBox: return Rgba{0.78f, 0.66f, 0.54f, 1.f};
    case Shape::Kind::kCylinder: return Rgba{0.42f, 0.60f, 0.82f, 1.f};
    case Shape::Kind::kSphere: return Rgba{0.50f, 0.76f, 0.48f, 1.f};
    case Shape::Kind::kMesh: return Rgba{0.72f, 0.60f, 0.82f, 1.f};
  }
  return Rgba{0.7f, 0.7f, 0.7f, 1.f};
}

}  // namespace apfsim::render

namespace apfsim::render::detail {

Status build_scene_geometry(const SceneSpec& spec, bool with_edges, SceneGeometry* out) {
  const TessellationOptions topt;
  TriangleSoup& soup = out->obstacles;
  for (std::size_t i = 0; i < spec.world.obstacles.size(); ++i) {
    const Shape& sh = spec.world.obstacles[i];
    const std::size_t first = soup.triangle_count();
    const Status st = tessellate_shape(sh, topt, &soup, with_edges ? &out->edges : nullptr);
    if (!st.ok()) {
      return Status::Error(st.code, "render_scene: obstacle " + std::to_string(i) +
                                        (sh.source.empty() ? "" : " (" + sh.source + ")") + ": " + st.message);
    }
    const Rgba c = i < spec.obstacle_colors.size() ? spec.obstacle_colors[i] : default_obstacle_color(sh.kind);
    out->ranges.push_back(SoupRange{first, soup.triangle_count() - first, c});
  }
  const TriangleMesh vmesh = spec.vehicle_mesh.empty() ? default_vehicle_mesh() : spec.vehicle_mesh;
  for (std::size_t i = 0; i < spec.vehicle_poses.size(); ++i) {
    TriangleSoup vs;
    if (!spec.vehicle_poses[i].matrix().allFinite()) continue;
    const Status st = append_mesh(vmesh, spec.vehicle_poses[i], &vs);
    if (!st.ok()) return Status::Error(st.code, "render_scene: vehicle mesh: " + st.message);
    out->vehicles.push_back(std::move(vs));
  }
  return Status::Ok();
}

}  // namespace apfsim::render::detail
