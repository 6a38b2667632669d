#include "render/gl/gl_functions.hpp"

#include <cstdio>
#include <stdexcept>

namespace radar4d::render {

std::string gl_error_name(GLenum error) {
  switch (error) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: {
      char hex[16];
      std::snprintf(hex, sizeof hex, "0x%04X", static_cast<unsigned>(error));
      return std::string("GL error ") + hex;
    }
  }
}

void check_gl(const char* what) {
  GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  std::string message = std::string("OpenGL error in ") + what + ":";
  // glGetError returns one flag per call; a few calls drain them (bounded, in case a broken
  // driver never returns GL_NO_ERROR).
  for (int i = 0; i < 8 && error != GL_NO_ERROR; ++i, error = glGetError()) message += " " + gl_error_name(error);
  throw std::logic_error(message);
}

}  // namespace radar4d::render
