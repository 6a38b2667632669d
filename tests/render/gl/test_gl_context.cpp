// The off-screen context: an OpenGL 3.3+ core profile with the determinism pins applied.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "render/gl/gl_context.hpp"
#include "render/gl/gl_functions.hpp"

namespace radar4d::render {
namespace {

TEST(GlContext, IsA33CoreProfile) {
  const auto context = create_offscreen_gl_context(64, 32);
  ASSERT_NE(context, nullptr);
  EXPECT_EQ(context->width_px(), 64);
  EXPECT_EQ(context->height_px(), 32);
  context->make_current();
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  check_gl("version queries");
  EXPECT_GE(major * 10 + minor, 33) << major << "." << minor;
  EXPECT_NE(profile & GL_CONTEXT_CORE_PROFILE_BIT, 0) << "profile mask " << profile;
  EXPECT_FALSE(glIsEnabled(GL_DITHER));

  const std::string description = context->description();
  const auto slash = description.find(" / ");
  ASSERT_NE(slash, std::string::npos) << description;
  EXPECT_NE(description.find("Core Profile"), std::string::npos) << description;
  std::printf("GL: %s\n", description.c_str());
}

TEST(GlContext, PinsTheLlvmpipeVectorWidth) {
  const auto context = create_offscreen_gl_context(8, 8);
  const char* width = std::getenv("LP_NATIVE_VECTOR_WIDTH");
  ASSERT_NE(width, nullptr);
  if (std::string(width) == "256" && context->description().find("llvmpipe") != std::string::npos) {
    EXPECT_NE(context->description().find("256 bits"), std::string::npos) << context->description();
  }
}

TEST(GlContext, RejectsBadSizes) {
  EXPECT_THROW(create_offscreen_gl_context(0, 10), std::invalid_argument);
  EXPECT_THROW(create_offscreen_gl_context(10, -1), std::invalid_argument);
  EXPECT_THROW(create_offscreen_gl_context(1 << 20, 16), std::invalid_argument);
}

TEST(GlContext, GlErrorsThrowWithTheirName) {
  const auto context = create_offscreen_gl_context(8, 8);
  glEnable(0x1234);  // not a capability: GL_INVALID_ENUM
  try {
    check_gl("a bad glEnable");
    FAIL() << "no exception";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("GL_INVALID_ENUM"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a bad glEnable"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(check_gl("nothing pending"));
}

}  // namespace
}  // namespace radar4d::render
