#include "render/gl/gl_context.hpp"

namespace radar4d::render {

GlContext::~GlContext() = default;

}  // namespace radar4d::render
