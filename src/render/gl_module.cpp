// Loading the GL module (scene_gl.hpp) and the context functions of
// gl_context.hpp, which forward to it.
#include "render/scene_gl.hpp"

#include "core/module.hpp"

#include <mutex>

#ifndef APFSIM_GL_MODULE_BUILD_PATH
#error "APFSIM_GL_MODULE_BUILD_PATH: the module's path in the build tree (src/render/CMakeLists.txt)"
#endif

namespace apfsim::render {
namespace detail {

const GlBackend* gl_backend(std::string* error) {
  static std::once_flag once;
  static const GlBackend* backend = nullptr;
  static std::string load_error;
  std::call_once(once, [] {
    using Entry = const GlBackend* (*)();
    std::string e;
    auto entry = reinterpret_cast<Entry>(core::open_module_entry(
        "libapfsim_gl.so", APFSIM_GL_MODULE_BUILD_PATH, "APFSIM_GL_MODULE",
        reinterpret_cast<const void*>(&gl_backend), "apfsim_gl_backend_v1", &e));
    backend = entry ? entry() : nullptr;
    if (!backend) load_error = "render: " + e;
  });
  if (!backend && error) *error = load_error;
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
