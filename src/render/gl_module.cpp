// Loading the GL module (scene_gl.hpp) and the context functions of
// gl_context.hpp, which forward to it.
#include "render/scene_gl.hpp"

#include "core/module.hpp"

#ifndef APFSIM_GL_MODULE_BUILD_PATH
#error "APFSIM_GL_MODULE_BUILD_PATH: the module's path in the build tree (src/render/CMakeLists.txt)"
#endif

namespace apfsim::render {
namespace detail {

const GlBackend* gl_backend(std::string* error) {
  static core::LazyModule module("libapfsim_gl.so", APFSIM_GL_MODULE_BUILD_PATH, "APFSIM_GL_MODULE",
                                 "apfsim_gl_backend_v1");
  std::string e;
  using Entry = const GlBackend* (*)();
  const auto entry = reinterpret_cast<Entry>(module.entry(reinterpret_cast<const void*>(&gl_backend), &e));
  const GlBackend* backend = entry ? entry() : nullptr;
  if (!backend && error) *error = "render: " + e;
  return backend;
}

}  // namespace detail

Status create_osmesa_context(int width, int height, std::unique_ptr<GlContext>* out) {
  std::string e;
  const detail::GlBackend* gl = detail::gl_backend(&e);
  if (!gl) return Status::Error(Status::Code::kInternal, e);
  return gl->osmesa_context(width, height, out);
}

Status create_offscreen_context(int width, int height, std::unique_ptr<GlContext>* out) {
  return create_osmesa_context(width, height, out);
}

}  // namespace apfsim::render
