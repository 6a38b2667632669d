// An opaque 8-bit sRGB color, the one color type of render/: colormaps return it, the canvas
// draws with it, and bgr() hands it to OpenCV (whose images are B, G, R).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace radar4d::render {

struct Rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;

  constexpr bool operator==(const Rgb8&) const = default;
  cv::Vec3b bgr() const { return {b, g, r}; }
  cv::Scalar scalar() const { return {static_cast<double>(b), static_cast<double>(g), static_cast<double>(r)}; }
  static Rgb8 from_bgr(const cv::Vec3b& v) { return {v[2], v[1], v[0]}; }
};

}  // namespace radar4d::render
