// OSMesa back end of GlContext. The only file that includes GL/osmesa.h.
// Part of the module libapfsim_gl.so (scene_gl.hpp).
#include "render/gl_context.hpp"
#include "render/scene_gl.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <vector>

namespace apfsim::render {
namespace {

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(OSMesaContext ctx, int w, int h)
      : ctx_(ctx), w_(w), h_(h), buffer_(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4u) {}
  ~OsMesaContext() override {
    if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx_);
  }
  int width() const override { return w_; }
  int height() const override { return h_; }
  Status make_current() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w_, h_)) {
      return Status::Error(Status::Code::kInternal, "OSMesaMakeCurrent failed");
    }
    return Status::Ok();
  }
  std::string description() const override {
    std::string d = "osmesa";
    if (OSMesaGetCurrentContext() == ctx_) {
      const GLubyte* r = glGetString(GL_RENDERER);
      const GLubyte* v = glGetString(GL_VERSION);
      if (r) d += std::string(" / ") + reinterpret_cast<const char*>(r);
      if (v) d += std::string(" / GL ") + reinterpret_cast<const char*>(v);
    }
    return d;
  }

 private:
  OSMesaContext ctx_;
  int w_, h_;
  std::vector<unsigned char> buffer_;
};

}  // namespace

namespace detail {

Status osmesa_context(int width, int height, std::unique_ptr<GlContext>* out) {
  if (!out) return Status::Error(Status::Code::kInvalidInput, "create_osmesa_context: null output");
  if (width <= 0 || height <= 0) {
    return Status::Error(Status::Code::kInvalidInput, "create_osmesa_context: size must be positive, got " +
                                                          std::to_string(width) + "x" + std::to_string(height));
  }
  // Legacy fixed-function GL: ask for a compatibility profile explicitly.
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,   OSMESA_DEPTH_BITS,   24,
                         OSMESA_STENCIL_BITS, 8,       OSMESA_ACCUM_BITS,   0,
                         OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx) ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!ctx) return Status::Error(Status::Code::kInternal, "OSMesaCreateContext failed (is libOSMesa working?)");
  auto c = std::make_unique<OsMesaContext>(ctx, width, height);
  Status st = c->make_current();
  if (!st.ok()) return st;
  GLint max_dims[2] = {0, 0};
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_dims);
  if (max_dims[0] > 0 && (width > max_dims[0] || height > max_dims[1])) {
    return Status::Error(Status::Code::kInvalidInput,
                         "create_osmesa_context: " + std::to_string(width) + "x" + std::to_string(height) +
                             " exceeds GL_MAX_VIEWPORT_DIMS " + std::to_string(max_dims[0]) + "x" +
                             std::to_string(max_dims[1]));
  }
  // Rows bottom-up in the buffer, like glReadPixels.
  OSMesaPixelStore(OSMESA_Y_UP, 1);
  *out = std::move(c);
  return Status::Ok();
}

}  // namespace detail

}  // namespace apfsim::render
