// GL drawing into an RGBA8 framebuffer object of a given size: images as textures (exact
// pixels, nearest), filled discs with a 1-px outline, rectangles and rectangle outlines, and the
// read-back into an OpenCV image. The panels draw through this class only.
//
// Coordinates are OpenCV pixels: u right, v down, pixel centres at integers, so pixel (u, v)
// covers [u − 0.5, u + 0.5] × [v − 0.5, v + 0.5]. Integer rectangles cover exactly their pixels;
// a disc covers the pixels whose centres lie within its radius. Nothing is blended, antialiased
// or dithered: every pixel is one of the colors drawn, so renders are byte-identical.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "render/color.hpp"
#include "render/gl/gl_context.hpp"

namespace radar4d::render {

struct Disc {
  float u_px = 0;
  float v_px = 0;
  float radius_px = 1;  // outer radius, outline included
  Rgb8 fill;
  Rgb8 outline;  // the ring of pixels whose centre distance lies in (radius − 1, radius]
};

struct FilledRect {
  cv::Rect rect;  // pixels rect.x .. rect.x + width − 1, rect.y .. rect.y + height − 1
  Rgb8 color;
};

class Canvas {
 public:
  // Compiles the shaders on `context` (made current); the context must outlive the canvas.
  explicit Canvas(GlContext& context);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  // Starts a picture: makes the context current, binds a width × height framebuffer (kept and
  // reused while the size stays) and clears it. std::invalid_argument when the size is not
  // positive or exceeds the context's.
  void begin(int width_px, int height_px, Rgb8 clear = {});
  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }

  // Draws an OpenCV (B, G, R) image into `target`: pixel (x, y) of the target shows source
  // pixel (x · w_src / w_target, y · h_src / h_target) in integers (exact at 1:1).
  void draw_image(const cv::Mat3b& bgr, const cv::Rect& target);
  void draw_image(const cv::Mat3b& bgr) { draw_image(bgr, {0, 0, width_px_, height_px_}); }

  // Discs in the order given (later ones on top).
  void draw_discs(std::span<const Disc> discs);
  void fill_rects(std::span<const FilledRect> rects);
  void fill_rect(const cv::Rect& rect, Rgb8 color);
  // An outline `line_width_px` wide, drawn inside `rect`.
  void draw_rect_outline(const cv::Rect& rect, int line_width_px, Rgb8 color);

  // The picture so far, rows top-down, as an OpenCV B, G, R image.
  cv::Mat3b read_bgr();

 private:
  struct Gl;
  void require_picture(const char* what) const;

  GlContext& context_;
  std::unique_ptr<Gl> gl_;
  int width_px_ = 0;
  int height_px_ = 0;
};

}  // namespace radar4d::render
