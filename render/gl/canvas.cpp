#include "render/gl/canvas.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

#include "render/gl/gl_functions.hpp"

namespace radar4d::render {
namespace {

// Positions reach the shaders in GL window coordinates (pixels, origin bottom-left, pixel
// centres at half-integers); u_size turns them into clip coordinates.
constexpr const char* kSolidVertex = R"(#version 330 core
layout(location = 0) in vec2 a_position;
layout(location = 1) in vec4 a_color;
uniform vec2 u_size;
flat out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = vec4(a_position / u_size * 2.0 - 1.0, 0.0, 1.0);
}
)";

constexpr const char* kSolidFragment = R"(#version 330 core
flat in vec4 v_color;
out vec4 o_color;
void main() { o_color = v_color; }
)";

// One instanced quad per disc, a pixel larger than the disc on every side; the fragment shader
// keeps the pixels whose centres lie within the radius. Quads (not GL_POINTS) so the result does
// not depend on point-size limits or on how a driver clips wide points at the edges.
constexpr const char* kDiscVertex = R"(#version 330 core
layout(location = 0) in vec2 a_centre;
layout(location = 1) in float a_radius;
layout(location = 2) in vec4 a_fill;
layout(location = 3) in vec4 a_outline;
uniform vec2 u_size;
flat out vec2 v_centre;
flat out float v_radius;
flat out vec4 v_fill;
flat out vec4 v_outline;
void main() {
  v_centre = a_centre;
  v_radius = a_radius;
  v_fill = a_fill;
  v_outline = a_outline;
  vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  vec2 p = a_centre + corner * (a_radius + 1.0);
  gl_Position = vec4(p / u_size * 2.0 - 1.0, 0.0, 1.0);
}
)";

constexpr const char* kDiscFragment = R"(#version 330 core
flat in vec2 v_centre;
flat in float v_radius;
flat in vec4 v_fill;
flat in vec4 v_outline;
out vec4 o_color;
void main() {
  vec2 d = gl_FragCoord.xy - v_centre;
  float d2 = dot(d, d);
  if (d2 > v_radius * v_radius) discard;
  float inner = max(v_radius - 1.0, 0.0);
  o_color = d2 > inner * inner ? v_outline : v_fill;
}
)";

// The target rectangle as a quad; texels fetched by integer arithmetic (no filtering, no
// interpolated texture coordinates), the image's first row at the top of the target.
constexpr const char* kImageVertex = R"(#version 330 core
uniform vec2 u_size;
uniform ivec4 u_target;  // x, y (bottom-left, window coordinates), width, height
void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
  vec2 p = vec2(u_target.xy) + corner * vec2(u_target.zw);
  gl_Position = vec4(p / u_size * 2.0 - 1.0, 0.0, 1.0);
}
)";

constexpr const char* kImageFragment = R"(#version 330 core
uniform sampler2D u_image;
uniform ivec4 u_target;
uniform ivec2 u_image_size;
out vec4 o_color;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) - u_target.xy;
  int x = p.x;
  int y = u_target.w - 1 - p.y;
  ivec2 texel = ivec2((x * u_image_size.x) / u_target.z, (y * u_image_size.y) / u_target.w);
  o_color = vec4(texelFetch(u_image, texel, 0).rgb, 1.0);
}
)";

GLuint compile(GLenum type, const char* source, const char* name) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    std::array<char, 2048> log{};
    glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    glDeleteShader(shader);
    throw std::logic_error(std::string("cannot compile the ") + name + " shader: " + log.data());
  }
  return shader;
}

GLuint link(const char* vertex, const char* fragment, const char* name) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex, name);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, name);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    std::array<char, 2048> log{};
    glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    glDeleteProgram(program);
    throw std::logic_error(std::string("cannot link the ") + name + " program: " + log.data());
  }
  check_gl(name);
  return program;
}

struct SolidVertex {
  float x, y;
  std::uint8_t rgba[4];
};
static_assert(sizeof(SolidVertex) == 12);

struct DiscInstance {
  float x, y, radius;
  std::uint8_t fill[4];
  std::uint8_t outline[4];
};
static_assert(sizeof(DiscInstance) == 20);

void set_rgba(std::uint8_t* out, Rgb8 c) {
  out[0] = c.r;
  out[1] = c.g;
  out[2] = c.b;
  out[3] = 255;
}

const void* offset(std::size_t bytes) { return reinterpret_cast<const void*>(bytes); }

}  // namespace

struct Canvas::Gl {
  GLuint solid_program = 0, disc_program = 0, image_program = 0;
  GLint solid_size = -1, disc_size = -1, image_size = -1, image_target_v = -1,
        image_image_size = -1, image_sampler = -1;
  GLuint solid_vao = 0, disc_vao = 0, image_vao = 0;
  GLuint solid_vbo = 0, disc_vbo = 0;
  GLuint texture = 0;
  GLuint framebuffer = 0, renderbuffer = 0;
  int framebuffer_width = 0, framebuffer_height = 0;
  std::vector<SolidVertex> solid_vertices;
  std::vector<DiscInstance> disc_instances;
  std::vector<std::uint8_t> readback;

  ~Gl() {
    glDeleteProgram(solid_program);
    glDeleteProgram(disc_program);
    glDeleteProgram(image_program);
    const GLuint vaos[] = {solid_vao, disc_vao, image_vao};
    glDeleteVertexArrays(3, vaos);
    const GLuint buffers[] = {solid_vbo, disc_vbo};
    glDeleteBuffers(2, buffers);
    glDeleteTextures(1, &texture);
    glDeleteFramebuffers(1, &framebuffer);
    glDeleteRenderbuffers(1, &renderbuffer);
  }
};

Canvas::Canvas(GlContext& context) : context_(context), gl_(std::make_unique<Gl>()) {
  context_.make_current();
  Gl& g = *gl_;
  g.solid_program = link(kSolidVertex, kSolidFragment, "solid");
  g.disc_program = link(kDiscVertex, kDiscFragment, "disc");
  g.image_program = link(kImageVertex, kImageFragment, "image");
  g.solid_size = glGetUniformLocation(g.solid_program, "u_size");
  g.disc_size = glGetUniformLocation(g.disc_program, "u_size");
  g.image_size = glGetUniformLocation(g.image_program, "u_size");
  g.image_target_v = glGetUniformLocation(g.image_program, "u_target");
  g.image_image_size = glGetUniformLocation(g.image_program, "u_image_size");
  g.image_sampler = glGetUniformLocation(g.image_program, "u_image");

  glGenVertexArrays(1, &g.solid_vao);
  glGenVertexArrays(1, &g.disc_vao);
  glGenVertexArrays(1, &g.image_vao);
  glGenBuffers(1, &g.solid_vbo);
  glGenBuffers(1, &g.disc_vbo);

  glBindVertexArray(g.solid_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.solid_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(SolidVertex), offset(offsetof(SolidVertex, x)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(SolidVertex), offset(offsetof(SolidVertex, rgba)));

  glBindVertexArray(g.disc_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.disc_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(DiscInstance), offset(offsetof(DiscInstance, x)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, sizeof(DiscInstance), offset(offsetof(DiscInstance, radius)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(DiscInstance), offset(offsetof(DiscInstance, fill)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(DiscInstance), offset(offsetof(DiscInstance, outline)));
  for (GLuint a = 0; a < 4; ++a) glVertexAttribDivisor(a, 1);
  glBindVertexArray(0);

  glGenTextures(1, &g.texture);
  glBindTexture(GL_TEXTURE_2D, g.texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);

  glGenFramebuffers(1, &g.framebuffer);
  glGenRenderbuffers(1, &g.renderbuffer);
  check_gl("Canvas setup");
}

Canvas::~Canvas() {
  // The GL objects belong to the context: delete them with it current.
  try {
    context_.make_current();
  } catch (...) {
  }
  gl_.reset();
}

void Canvas::begin(int width_px, int height_px, Rgb8 clear) {
  if (width_px <= 0 || height_px <= 0 || width_px > context_.width_px() || height_px > context_.height_px()) {
    throw std::invalid_argument("a canvas of " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                                " pixels does not fit the GL context's " + std::to_string(context_.width_px()) + "x" +
                                std::to_string(context_.height_px()));
  }
  context_.make_current();
  Gl& g = *gl_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.framebuffer);
  if (g.framebuffer_width != width_px || g.framebuffer_height != height_px) {
    glBindRenderbuffer(GL_RENDERBUFFER, g.renderbuffer);
    // One sample per pixel: no multisampling.
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_px, height_px);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.renderbuffer);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw std::logic_error("framebuffer of " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                             " is incomplete (status " + std::to_string(status) + ")");
    }
    g.framebuffer_width = width_px;
    g.framebuffer_height = height_px;
  }
  width_px_ = width_px;
  height_px_ = height_px;
  // The pinned state, set on every picture in case something else changed it.
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_MULTISAMPLE);
  glViewport(0, 0, width_px, height_px);
  glClearColor(clear.r / 255.0f, clear.g / 255.0f, clear.b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  check_gl("Canvas::begin");
}

void Canvas::require_picture(const char* what) const {
  if (width_px_ <= 0) throw std::logic_error(std::string("Canvas::") + what + " before Canvas::begin");
}

void Canvas::draw_image(const cv::Mat3b& bgr, const cv::Rect& target) {
  require_picture("draw_image");
  if (bgr.empty() || target.width <= 0 || target.height <= 0) return;
  Gl& g = *gl_;
  const cv::Mat3b image = bgr.isContinuous() ? bgr : bgr.clone();
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.cols, image.rows, 0, GL_BGR, GL_UNSIGNED_BYTE, image.data);
  glUseProgram(g.image_program);
  glUniform2f(g.image_size, static_cast<float>(width_px_), static_cast<float>(height_px_));
  // Window coordinates: the target's bottom edge, counted from the bottom of the picture.
  glUniform4i(g.image_target_v, target.x, height_px_ - (target.y + target.height), target.width, target.height);
  glUniform2i(g.image_image_size, image.cols, image.rows);
  glUniform1i(g.image_sampler, 0);
  glBindVertexArray(g.image_vao);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glBindVertexArray(0);
  check_gl("Canvas::draw_image");
}

void Canvas::draw_discs(std::span<const Disc> discs) {
  require_picture("draw_discs");
  if (discs.empty()) return;
  Gl& g = *gl_;
  g.disc_instances.resize(discs.size());
  for (std::size_t i = 0; i < discs.size(); ++i) {
    DiscInstance& d = g.disc_instances[i];
    d.x = discs[i].u_px + 0.5f;
    d.y = static_cast<float>(height_px_) - (discs[i].v_px + 0.5f);
    d.radius = discs[i].radius_px;
    set_rgba(d.fill, discs[i].fill);
    set_rgba(d.outline, discs[i].outline);
  }
  glUseProgram(g.disc_program);
  glUniform2f(g.disc_size, static_cast<float>(width_px_), static_cast<float>(height_px_));
  glBindVertexArray(g.disc_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.disc_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.disc_instances.size() * sizeof(DiscInstance)),
               g.disc_instances.data(), GL_STREAM_DRAW);
  // Primitives are rasterized in order (instances too), so later discs cover earlier ones.
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(g.disc_instances.size()));
  glBindVertexArray(0);
  check_gl("Canvas::draw_discs");
}

void Canvas::fill_rects(std::span<const FilledRect> rects) {
  require_picture("fill_rects");
  Gl& g = *gl_;
  g.solid_vertices.clear();
  g.solid_vertices.reserve(rects.size() * 6);
  const float h = static_cast<float>(height_px_);
  for (const FilledRect& r : rects) {
    if (r.rect.width <= 0 || r.rect.height <= 0) continue;
    // Edges on pixel boundaries: exactly the rectangle's pixel centres are inside.
    const float x0 = static_cast<float>(r.rect.x), x1 = static_cast<float>(r.rect.x + r.rect.width);
    const float y0 = h - static_cast<float>(r.rect.y + r.rect.height), y1 = h - static_cast<float>(r.rect.y);
    SolidVertex v{};
    set_rgba(v.rgba, r.color);
    const std::array<std::array<float, 2>, 6> corners{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}}};
    for (const auto& c : corners) {
      v.x = c[0];
      v.y = c[1];
      g.solid_vertices.push_back(v);
    }
  }
  if (g.solid_vertices.empty()) return;
  glUseProgram(g.solid_program);
  glUniform2f(g.solid_size, static_cast<float>(width_px_), h);
  glBindVertexArray(g.solid_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.solid_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(g.solid_vertices.size() * sizeof(SolidVertex)),
               g.solid_vertices.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(g.solid_vertices.size()));
  glBindVertexArray(0);
  check_gl("Canvas::fill_rects");
}

void Canvas::fill_rect(const cv::Rect& rect, Rgb8 color) {
  const FilledRect r{rect, color};
  fill_rects(std::span<const FilledRect>(&r, 1));
}

void Canvas::draw_rect_outline(const cv::Rect& rect, int line_width_px, Rgb8 color) {
  if (rect.width <= 0 || rect.height <= 0 || line_width_px <= 0) return;
  const int w = std::min({line_width_px, (rect.width + 1) / 2, (rect.height + 1) / 2});
  const std::array<FilledRect, 4> sides{{
      {{rect.x, rect.y, rect.width, w}, color},                                 // top
      {{rect.x, rect.y + rect.height - w, rect.width, w}, color},               // bottom
      {{rect.x, rect.y + w, w, rect.height - 2 * w}, color},                    // left
      {{rect.x + rect.width - w, rect.y + w, w, rect.height - 2 * w}, color},  // right
  }};
  fill_rects(sides);
}

cv::Mat3b Canvas::read_bgr() {
  require_picture("read_bgr");
  Gl& g = *gl_;
  const std::size_t row_bytes = static_cast<std::size_t>(width_px_) * 4;
  g.readback.resize(row_bytes * static_cast<std::size_t>(height_px_));
  glBindFramebuffer(GL_FRAMEBUFFER, g.framebuffer);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glReadPixels(0, 0, width_px_, height_px_, GL_RGBA, GL_UNSIGNED_BYTE, g.readback.data());
  check_gl("Canvas::read_bgr");
  // GL's rows run bottom-up: flip them while swapping R and B.
  cv::Mat3b out(height_px_, width_px_);
  for (int v = 0; v < height_px_; ++v) {
    const std::uint8_t* src = g.readback.data() + row_bytes * static_cast<std::size_t>(height_px_ - 1 - v);
    cv::Vec3b* dst = out[v];
    for (int u = 0; u < width_px_; ++u, src += 4) dst[u] = cv::Vec3b(src[2], src[1], src[0]);
  }
  return out;
}

}  // namespace radar4d::render
