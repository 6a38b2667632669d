// The OSMesa implementation of GlContext: the only file of the product that includes OSMesa.
// Mesa 25.1 dropped OSMesa; an EGL surfaceless context replaces this file, nothing else.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "render/gl/gl_context.hpp"

namespace radar4d::render {
namespace {

class OsMesaGlContext final : public GlContext {
 public:
  OsMesaGlContext(OSMesaContext context, int width_px, int height_px)
      : context_(context),
        width_px_(width_px),
        height_px_(height_px),
        // OSMesa needs a color buffer to make the context current; canvases never draw into
        // it (they use framebuffer objects), so it is left uninitialised and stays untouched.
        buffer_(new unsigned char[static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * 4]) {
    make_current();
    // Pinned state: no dithering. Multisampling is off because the canvas's framebuffers
    // have one sample per pixel.
    glDisable(GL_DITHER);
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    description_ = std::string(renderer ? renderer : "?") + " / " + (version ? version : "?");
  }
  ~OsMesaGlContext() override {
    // Unbind first, so no thread is left with a destroyed context current.
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context_);
  }
  OsMesaGlContext(const OsMesaGlContext&) = delete;
  OsMesaGlContext& operator=(const OsMesaGlContext&) = delete;

  int width_px() const override { return width_px_; }
  int height_px() const override { return height_px_; }
  std::string description() const override { return description_; }
  void make_current() override {
    if (OSMesaGetCurrentContext() == context_) return;
    if (!OSMesaMakeCurrent(context_, buffer_.get(), GL_UNSIGNED_BYTE, width_px_, height_px_)) {
      throw std::runtime_error("OSMesaMakeCurrent failed for a " + std::to_string(width_px_) + "x" +
                               std::to_string(height_px_) + " buffer");
    }
  }

 private:
  OSMesaContext context_;
  int width_px_;
  int height_px_;
  std::unique_ptr<unsigned char[]> buffer_;
  std::string description_;
};

}  // namespace

std::unique_ptr<GlContext> create_offscreen_gl_context(int max_width_px, int max_height_px) {
  if (max_width_px <= 0 || max_height_px <= 0) {
    throw std::invalid_argument("an OpenGL context needs a positive size, not " + std::to_string(max_width_px) +
                                "x" + std::to_string(max_height_px));
  }
  // llvmpipe reads its vector width once, when its screen is created: set it before the first
  // context. An explicit setting in the environment wins (overwrite = 0).
  setenv("LP_NATIVE_VECTOR_WIDTH", "256", 0);

  const int attributes[] = {OSMESA_FORMAT,        OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,    0,
                            OSMESA_STENCIL_BITS,  0,
                            OSMESA_ACCUM_BITS,    0,
                            OSMESA_PROFILE,       OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 3,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context == nullptr) throw std::runtime_error("OSMesa cannot create an OpenGL 3.3 core-profile context");
  int max_width = 0, max_height = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_width);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_height);
  if ((max_width > 0 && max_width_px > max_width) || (max_height > 0 && max_height_px > max_height)) {
    OSMesaDestroyContext(context);
    throw std::invalid_argument("an OSMesa context is at most " + std::to_string(max_width) + "x" +
                                std::to_string(max_height) + " pixels, not " + std::to_string(max_width_px) + "x" +
                                std::to_string(max_height_px));
  }
  try {
    return std::make_unique<OsMesaGlContext>(context, max_width_px, max_height_px);
  } catch (...) {
    OSMesaDestroyContext(context);
    throw;
  }
}

}  // namespace radar4d::render
