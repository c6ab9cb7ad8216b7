// The module's entry point and its one frame (scene_gl.hpp).
#include "render/scene_gl.hpp"

#include "render/scene_draw.hpp"

namespace apfsim::render::detail {

Status draw_frame(const SceneSpec& spec, const SceneRenderOptions& opt, const SceneGeometry& geo, const Grid& grid,
                  const Camera& camera, int width, int height, int ss, double z_near, double z_far, Image* big) {
  std::unique_ptr<GlContext> ctx;
  Status st = osmesa_context(width, height, &ctx);
  if (!st.ok()) return st;
  begin_frame(width, height, opt.background, camera, z_near, z_far);
  draw_opaque(spec, geo, grid, camera);
  draw_lines_and_points(spec, opt, geo, grid, ss);
  draw_ghosts(spec, geo);
  return read_frame(width, height, big);
}

}  // namespace apfsim::render::detail

extern "C" __attribute__((visibility("default"))) const apfsim::render::detail::GlBackend* apfsim_gl_backend_v1() {
  static const apfsim::render::detail::GlBackend backend{&apfsim::render::detail::osmesa_context,
                                                          &apfsim::render::detail::draw_frame};
  return &backend;
}
