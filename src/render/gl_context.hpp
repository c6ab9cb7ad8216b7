// Offscreen GL context, independent of how it was created. The drawing code
// only needs a current context with an RGBA colour buffer and a depth
// buffer of the requested size; it reads results back with glReadPixels.
// OSMesa is the only back end today (gl_context_osmesa.cpp); an EGL one can
// be added behind create_offscreen_context without touching the drawing code.
#pragma once

#include "core/types.hpp"

#include <memory>
#include <string>

namespace apfsim::render {

class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  virtual int width() const = 0;
  virtual int height() const = 0;
  // Makes this context current on the calling thread.
  virtual Status make_current() = 0;
  // "osmesa", ... plus the GL renderer string once current.
  virtual std::string description() const = 0;
};

// OSMesa (Mesa software rasteriser): RGBA8 colour, 24-bit depth, 8-bit
// stencil, legacy (compatibility) GL. Made current on success.
Status create_osmesa_context(int width, int height, std::unique_ptr<GlContext>* out);

// The default offscreen back end (OSMesa today). Made current on success.
Status create_offscreen_context(int width, int height, std::unique_ptr<GlContext>* out);

}  // namespace apfsim::render
