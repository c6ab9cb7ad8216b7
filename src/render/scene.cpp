// render_scene(): validates the request, builds the geometry, picks the clip
// planes, draws the GL passes into an offscreen context (supersampled) and
// resolves the image; write_scene_png() adds the auto camera and the PNG.
// Extents: scene_bounds.cpp; framing: scene_camera.cpp; tessellation:
// scene_geometry.cpp; GL passes: scene_draw.cpp, in the module loaded on the
// first render (scene_gl.hpp); context: gl_context.hpp.
#include "render/scene.hpp"

#include "render/cairo_util.hpp"
#include "render/scene_bounds.hpp"
#include "render/scene_geometry.hpp"
#include "render/scene_gl.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

namespace apfsim::render {
namespace {

using detail::Bounds;
using detail::corners;
using detail::Grid;

Status check_image_size(const SceneRenderOptions& opt) {
  if (opt.width <= 0 || opt.height <= 0 || opt.width > 16384 || opt.height > 16384) {
    return Status::Error(Status::Code::kInvalidInput, "render_scene: image size must be in 1..16384, got " +
                                                          std::to_string(opt.width) + "x" + std::to_string(opt.height));
  }
  return Status::Ok();
}

// The requested supersampling, clamped to 1..4 and reduced until the
// rendered image fits in 8192 x 8192.
int supersample_factor(const SceneRenderOptions& opt) {
  int ss = std::clamp(opt.supersample, 1, 4);
  while (ss > 1 && (opt.width * ss > 8192 || opt.height * ss > 8192)) --ss;
  return ss;
}

// Near and far clip distances from everything that can be visible (the
// scene with its points, the ground grid; a box at the target otherwise).
void clip_planes(const SceneSpec& spec, const Grid& grid, const Camera& camera, double* z_near, double* z_far) {
  Bounds all;
  Vec3 lo, hi;
  if (scene_bounds(spec, true, &lo, &hi)) {
    all.add(lo);
    all.add(hi);
  }
  if (spec.world.ground) {
    all.add(Vec3(grid.x0, grid.y0, 0));
    all.add(Vec3(grid.x1, grid.y1, 0));
  }
  if (!all.valid()) {
    all.add(camera.target - Vec3::Ones());
    all.add(camera.target + Vec3::Ones());
  }
  const Vec3 fwd = (camera.target - camera.eye).normalized();
  double dmin = 1e300, dmax = -1e300;
  for (const Vec3& p : corners(all.lo, all.hi)) {
    const double d = (p - camera.eye).dot(fwd);
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  *z_far = std::max(1.0, dmax * 1.05 + 1.0);
  *z_near = std::max({0.02, 0.9 * dmin, *z_far * 2e-5});
}

// GL rows (bottom-up) to image rows, opaque, box-filtered down by `ss`,
// with the title on top.
Status resolve_image(Image* big, int ss, const std::string& title, Image* out) {
  flip_vertical(big);
  for (std::size_t i = 3; i < big->rgba.size(); i += 4) big->rgba[i] = 255;
  Image res;
  Status st = downsample(*big, ss, &res);
  if (!st.ok()) return st;
  if (!title.empty()) {
    st = detail::overlay_title(&res, title);
    if (!st.ok()) return st;
  }
  *out = std::move(res);
  return Status::Ok();
}

Status render_scene_impl(const SceneSpec& spec, const Camera& camera, const SceneRenderOptions& opt, Image* out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "render_scene: null output image");
  Status st = validate_camera(camera);
  if (!st.ok()) return st;
  st = check_image_size(opt);
  if (!st.ok()) return st;
  const int ss = supersample_factor(opt);

  detail::SceneGeometry geo;
  st = detail::build_scene_geometry(spec, opt.draw_edges, &geo);
  if (!st.ok()) return st;
  const Grid grid = detail::make_grid(spec);
  double z_near = 0.0, z_far = 0.0;
  clip_planes(spec, grid, camera, &z_near, &z_far);

  const int W = opt.width * ss, H = opt.height * ss;
  std::string e;
  const detail::GlBackend* gl = detail::gl_backend(&e);
  if (!gl) return Status::Error(Status::Code::kInternal, e);
  Image big;
  st = gl->draw_frame(spec, opt, geo, grid, camera, W, H, ss, z_near, z_far, &big);
  if (!st.ok()) return st;
  return resolve_image(&big, ss, spec.title, out);
}

}  // namespace

Status render_scene(const SceneSpec& spec, const Camera& camera, const SceneRenderOptions& opt, Image* out) {
  try {
    return render_scene_impl(spec, camera, opt, out);
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal, std::string("render_scene: ") + e.what());
  }
}

Status write_scene_png(const std::string& path, const SceneSpec& spec, const SceneRenderOptions& opt,
                       const Camera* camera) {
  const Camera cam = camera ? *camera : auto_camera(spec, opt.height > 0 ? static_cast<double>(opt.width) / opt.height : 1.0);
  Image img;
  Status st = render_scene(spec, cam, opt, &img);
  if (!st.ok()) return st;
  return write_png(path, img);
}

}  // namespace apfsim::render
