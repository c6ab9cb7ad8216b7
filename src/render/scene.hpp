// Lit 3D perspective render of a scene (obstacles, ground grid, vehicle
// poses, polylines, points) into an RGBA image / PNG, offscreen via GL.
#pragma once

#include "core/geometry.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"

#include <string>
#include <vector>

namespace apfsim::render {

struct Polyline3 {
  std::vector<Vec3> points;  // world frame
  Rgba color{0.1f, 0.3f, 0.9f, 1.f};
  float width_px = 3.f;      // in output pixels
  bool dashed = false;
  std::string label;         // not drawn; for callers' bookkeeping
};

struct SceneSpec {
  WorldGeometry world;
  // Optional colour per obstacle (same index as world.obstacles); missing
  // entries use a colour by shape kind.
  std::vector<Rgba> obstacle_colors;
  TriangleMesh vehicle_mesh;  // body frame; empty -> default_vehicle_mesh()
  std::vector<Eigen::Isometry3d> vehicle_poses;  // last = final pose (solid), others faint
  Rgba vehicle_color{0.95f, 0.45f, 0.08f, 1.f};
  float ghost_alpha = 0.22f;
  std::vector<Polyline3> lines;
  std::vector<Vec3> points;  // e.g. one LiDAR scan, world frame
  Rgba point_color{0.85f, 0.1f, 0.6f, 1.f};
  float point_size_px = 2.5f;
  std::string title;  // optional, drawn top-left
};

struct SceneRenderOptions {
  int width = 1600;
  int height = 1200;
  int supersample = 2;  // 1..4; renders at width*s x height*s and box-filters down
  Rgba background{0.93f, 0.95f, 0.98f, 1.f};
  bool draw_edges = true;  // dark outlines on box edges and cylinder rims
  bool draw_axes = true;   // x (red), y (green), z (blue) arrows at the world origin
};

// The colour an obstacle gets by its shape kind when SceneSpec gives none
// (scene.png; the replay page uses the same).
Rgba default_obstacle_color(Shape::Kind kind);

// World AABB of obstacles, line points and vehicle poses (vehicle padded by
// its mesh extent); points are included only when include_points is set.
// False when the scene has none of these.
bool scene_bounds(const SceneSpec& spec, bool include_points, Vec3* min_W, Vec3* max_W);

// Elevated oblique view (from -y, slightly -x, ~35 deg above the horizon)
// that frames all obstacles, lines and vehicle poses for the given aspect
// ratio (width / height). An empty scene gets a view of a 10 m square.
Camera auto_camera(const SceneSpec& spec, double aspect);

// Grid spacing (minor, major) in metres used for the ground, from the
// horizontal extent of the scene.
void ground_grid_spacing(double extent_m, double* minor_m, double* major_m);

Status render_scene(const SceneSpec& spec, const Camera& camera, const SceneRenderOptions& opt, Image* out);

// Renders with `camera`, or auto_camera() when camera is null, and writes a
// PNG.
Status write_scene_png(const std::string& path, const SceneSpec& spec, const SceneRenderOptions& opt,
                       const Camera* camera = nullptr);

}  // namespace apfsim::render
