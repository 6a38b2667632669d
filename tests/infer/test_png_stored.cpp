// The library-free PNG encoder of the infer-only build: OpenCV's decoder (libpng) reads its
// files back sample for sample, grayscale and RGB, with images small enough for one stored
// deflate block and large enough for several; bad arguments are rejected.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "infer/io/png_stored.hpp"

namespace radar4d::testing {
namespace {

std::vector<std::uint8_t> pattern(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>((i * 2654435761u) >> 13);
  return v;
}

cv::Mat decode(const std::vector<std::uint8_t>& png) {
  return cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8UC1, const_cast<std::uint8_t*>(png.data())),
                      cv::IMREAD_UNCHANGED);
}

TEST(PngStored, GrayscaleDecodesToTheSameSamples) {
  for (const auto& [w, h] : {std::pair{128, 128}, std::pair{1, 1}, std::pair{37, 23}, std::pair{640, 512}}) {
    const std::vector<std::uint8_t> samples = pattern(static_cast<std::size_t>(w) * h);
    const cv::Mat image = decode(infer::encode_png_stored(w, h, 1, samples));
    ASSERT_EQ(image.type(), CV_8UC1) << w << "x" << h;
    ASSERT_EQ(image.cols, w);
    ASSERT_EQ(image.rows, h);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) ASSERT_EQ(image.at<std::uint8_t>(r, c), samples[static_cast<std::size_t>(r) * w + c]);
    }
  }
}

TEST(PngStored, RgbDecodesToTheSameSamples) {
  const int w = 300, h = 101;  // 91 kB of scanlines: two stored blocks
  const std::vector<std::uint8_t> samples = pattern(static_cast<std::size_t>(w) * h * 3);
  const cv::Mat bgr = decode(infer::encode_png_stored(w, h, 3, samples));
  ASSERT_EQ(bgr.type(), CV_8UC3);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const cv::Vec3b px = bgr.at<cv::Vec3b>(r, c);
      const std::size_t i = (static_cast<std::size_t>(r) * w + c) * 3;
      ASSERT_EQ(px[2], samples[i]);
      ASSERT_EQ(px[1], samples[i + 1]);
      ASSERT_EQ(px[0], samples[i + 2]);
    }
  }
}

TEST(PngStored, RejectsBadArguments) {
  EXPECT_THROW(infer::encode_png_stored(2, 2, 2, pattern(8)), std::invalid_argument);
  EXPECT_THROW(infer::encode_png_stored(2, 2, 1, pattern(5)), std::invalid_argument);
  EXPECT_THROW(infer::encode_png_stored(0, 2, 1, {}), std::invalid_argument);
}

}  // namespace
}  // namespace radar4d::testing
