// The OpenGL 3.3 core API for the files that draw (canvas.cpp, tests): prototypes from
// glcorearb.h, resolved at link time against the library that provides the context (libOSMesa
// exports every GL entry point; an EGL context links libOpenGL instead). No loader: GLEW does
// not work with OSMesa. Only .cpp files include this header, never a public header.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>

#include <string>

namespace radar4d::render {

// Throws std::logic_error naming `what` and every pending GL error (GL_INVALID_ENUM, ...).
// The one place that checks glGetError.
void check_gl(const char* what);

// The readable name of a GL error code ("GL_INVALID_OPERATION").
std::string gl_error_name(GLenum error);

}  // namespace radar4d::render
