// Internal to apfsim_render: the legacy-GL passes of the 3D scene render,
// drawn into the current offscreen context, and the read-back of its
// colour buffer. `ss` is the supersampling factor (line widths and point
// sizes are scaled by it).
#pragma once

#include "render/scene.hpp"
#include "render/scene_bounds.hpp"
#include "render/scene_geometry.hpp"

namespace apfsim::render::detail {

// Viewport, cleared colour and depth buffers, depth test, and the camera's
// projection and view matrices.
void begin_frame(int width, int height, const Rgba& background, const Camera& camera, double z_near, double z_far);

// Lit, opaque geometry pushed back slightly so lines on it win: the ground,
// the obstacles and the vehicle at its final pose.
void draw_opaque(const SceneSpec& spec, const SceneGeometry& geo, const Grid& grid, const Camera& camera);

// Unlit lines and points, depth-tested: ground grid, world axes, obstacle
// outlines, the polylines and the point cloud.
void draw_lines_and_points(const SceneSpec& spec, const SceneRenderOptions& opt, const SceneGeometry& geo,
                           const Grid& grid, int ss);

// The earlier vehicle poses, faint: blended, no depth writes.
void draw_ghosts(const SceneSpec& spec, const SceneGeometry& geo);

// Finishes the frame and reads the width x height colour buffer, bottom
// row first as GL stores it. Fails on a pending GL error.
Status read_frame(int width, int height, Image* out);

}  // namespace apfsim::render::detail
