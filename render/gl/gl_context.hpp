// The off-screen OpenGL context behind one small interface (rendering-and-golden.md): OSMesa
// today (osmesa_context.cpp, the only file that includes OSMesa), an EGL surfaceless context
// later, without touching the canvas or the panels. Those never draw into the context's own
// buffer: a Canvas renders into a framebuffer object it creates.
#pragma once

#include <memory>
#include <string>

namespace radar4d::render {

class GlContext {
 public:
  virtual ~GlContext();
  // The largest framebuffer a canvas on this context may create.
  virtual int width_px() const = 0;
  virtual int height_px() const = 0;
  // "GL_RENDERER / GL_VERSION", e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile)
  // Mesa 22.3.6": the fingerprint a golden result records.
  virtual std::string description() const = 0;
  // Makes this context current on the calling thread (a canvas calls it before drawing, so
  // several contexts can live in one process).
  virtual void make_current() = 0;
};

// An OpenGL 3.3+ core-profile context, current on the calling thread, pinned for reproducible
// images: llvmpipe's vector width fixed (LP_NATIVE_VECTOR_WIDTH=256 unless the environment
// already sets it), no multisampling, dithering off. std::runtime_error when no such context
// can be created; std::invalid_argument for a non-positive or too large size.
std::unique_ptr<GlContext> create_offscreen_gl_context(int max_width_px, int max_height_px);

}  // namespace radar4d::render
