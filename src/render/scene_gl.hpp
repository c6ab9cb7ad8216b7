// The GL half of the scene render: the OSMesa context and the legacy-GL
// passes (gl_context_osmesa.cpp, scene_draw.cpp, scene_gl.cpp), built as
// the module libapfsim_gl.so and loaded on the first render.
//
// OSMesa brings Mesa's llvmpipe and with it LLVM, and the dynamic loader's
// relocation of them cost each apfsim process about 60 ms and 50 MB before
// main (measured 2026-12-17: `apfsim --version` 0.17 s and 100 MB resident
// with OSMesa and PCL linked). A run without images, a batch without
// --render and the Python module never map them.
#pragma once

#include "core/types.hpp"
#include "render/gl_context.hpp"
#include "render/scene.hpp"
#include "render/scene_bounds.hpp"
#include "render/scene_geometry.hpp"

#include <memory>
#include <string>

namespace apfsim::render::detail {

struct GlBackend {
  // create_osmesa_context (gl_context.hpp).
  Status (*osmesa_context)(int width, int height, std::unique_ptr<GlContext>* out);
  // Draws the scene into a width x height frame (supersampled by ss) and
  // reads it back bottom-up into *big.
  Status (*draw_frame)(const SceneSpec& spec, const SceneRenderOptions& opt, const SceneGeometry& geo,
                       const Grid& grid, const Camera& camera, int width, int height, int ss, double z_near,
                       double z_far, Image* big);
};

// In the module.
Status osmesa_context(int width, int height, std::unique_ptr<GlContext>* out);
Status draw_frame(const SceneSpec& spec, const SceneRenderOptions& opt, const SceneGeometry& geo, const Grid& grid,
                  const Camera& camera, int width, int height, int ss, double z_near, double z_far, Image* big);

// In apfsim_render: the module's functions, loaded once per process
// (thread-safe). Null with *error naming every path tried when it cannot be
// loaded. Looked for in $APFSIM_GL_MODULE if set, else beside the binary
// that holds this function (the apfsim executable, a test, the Python
// extension), else in the build directory it was built in.
const GlBackend* gl_backend(std::string* error);

}  // namespace apfsim::render::detail

// The module's one entry point.
extern "C" const apfsim::render::detail::GlBackend* apfsim_gl_backend_v1();
