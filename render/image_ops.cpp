#include "render/image_ops.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/thermal_display.hpp"

namespace radar4d::render {
namespace {

struct Span {
  int begin, end;
};

// Source ranges for each output index along one axis.
std::vector<Span> spans(int source, int target) {
  std::vector<Span> out(static_cast<std::size_t>(target));
  for (int x = 0; x < target; ++x) {
    const int lo = static_cast<int>(static_cast<long long>(x) * source / target);
    const int hi = static_cast<int>(static_cast<long long>(x + 1) * source / target);
    out[static_cast<std::size_t>(x)] = {lo, std::max(lo + 1, hi)};
  }
  return out;
}

void require_size(int width_px, int height_px) {
  if (width_px <= 0 || height_px <= 0) {
    throw std::invalid_argument("cannot resize to " + std::to_string(width_px) + "x" + std::to_string(height_px));
  }
}

}  // namespace

cv::Mat3b to_bgr(const Rgb8Image& image) {
  if (image.rgb.size() != 3 * static_cast<std::size_t>(image.width_px) * static_cast<std::size_t>(image.height_px)) {
    throw std::invalid_argument("Rgb8Image size and data disagree");
  }
  cv::Mat3b out(image.height_px, image.width_px);
  const std::uint8_t* src = image.rgb.data();
  for (int v = 0; v < image.height_px; ++v) {
    cv::Vec3b* row = out[v];
    for (int u = 0; u < image.width_px; ++u, src += 3) row[u] = cv::Vec3b(src[2], src[1], src[0]);
  }
  return out;
}

cv::Mat3b resize_exact(const cv::Mat3b& image, int width_px, int height_px) {
  require_size(width_px, height_px);
  if (image.cols == width_px && image.rows == height_px) return image.clone();
  if (image.empty()) throw std::invalid_argument("cannot resize an empty image");
  const std::vector<Span> xs = spans(image.cols, width_px), ys = spans(image.rows, height_px);
  cv::Mat3b out(height_px, width_px);
  for (int y = 0; y < height_px; ++y) {
    const Span sy = ys[static_cast<std::size_t>(y)];
    for (int x = 0; x < width_px; ++x) {
      const Span sx = xs[static_cast<std::size_t>(x)];
      unsigned sum[3] = {0, 0, 0};
      for (int v = sy.begin; v < sy.end; ++v) {
        const cv::Vec3b* row = image[v];
        for (int u = sx.begin; u < sx.end; ++u) {
          sum[0] += row[u][0];
          sum[1] += row[u][1];
          sum[2] += row[u][2];
        }
      }
      const unsigned n = static_cast<unsigned>((sy.end - sy.begin) * (sx.end - sx.begin));
      out(y, x) = cv::Vec3b(static_cast<std::uint8_t>((sum[0] + n / 2) / n), static_cast<std::uint8_t>((sum[1] + n / 2) / n),
                            static_cast<std::uint8_t>((sum[2] + n / 2) / n));
    }
  }
  return out;
}

cv::Mat1b resize_nearest(const cv::Mat1b& image, int width_px, int height_px) {
  require_size(width_px, height_px);
  if (image.cols == width_px && image.rows == height_px) return image.clone();
  if (image.empty()) throw std::invalid_argument("cannot resize an empty image");
  const std::vector<Span> xs = spans(image.cols, width_px), ys = spans(image.rows, height_px);
  cv::Mat1b out(height_px, width_px);
  for (int y = 0; y < height_px; ++y) {
    const std::uint8_t* row = image[ys[static_cast<std::size_t>(y)].begin];
    for (int x = 0; x < width_px; ++x) out(y, x) = row[xs[static_cast<std::size_t>(x)].begin];
  }
  return out;
}

cv::Mat3b darken_desaturate(const cv::Mat3b& image) {
  // In 1/256ths: saturation 90/256 ≈ 0.35, brightness 115/256 ≈ 0.45.
  constexpr int kSaturation = 90, kBrightness = 115;
  cv::Mat3b out(image.rows, image.cols);
  for (int v = 0; v < image.rows; ++v) {
    const cv::Vec3b* src = image[v];
    cv::Vec3b* dst = out[v];
    for (int u = 0; u < image.cols; ++u) {
      const int b = src[u][0], g = src[u][1], r = src[u][2];
      const int luma = (29 * b + 150 * g + 77 * r + 128) >> 8;
      for (int c = 0; c < 3; ++c) {
        const int mixed = (luma * (256 - kSaturation) + src[u][c] * kSaturation + 128) >> 8;
        dst[u][c] = static_cast<std::uint8_t>((mixed * kBrightness + 128) >> 8);
      }
    }
  }
  return out;
}

cv::Mat3b thermal_to_bgr(const TemperatureImage& thermal, Colormap map, double span_min_c, double span_max_c) {
  if (thermal.kelvin.size() != static_cast<std::size_t>(thermal.width_px) * static_cast<std::size_t>(thermal.height_px)) {
    throw std::invalid_argument("TemperatureImage size and data disagree");
  }
  if (!(span_max_c > span_min_c)) throw std::invalid_argument("the thermal span needs max > min");
  std::array<cv::Vec3b, 256> lut;
  for (int i = 0; i < 256; ++i) lut[static_cast<std::size_t>(i)] = map_color(map, i / 255.0).bgr();
  cv::Mat3b out(thermal.height_px, thermal.width_px);
  const float* k = thermal.kelvin.data();
  for (int v = 0; v < thermal.height_px; ++v) {
    cv::Vec3b* row = out[v];
    for (int u = 0; u < thermal.width_px; ++u, ++k) {
      row[u] = lut[thermal_display_grey(static_cast<double>(*k) - kZeroCelsiusK, span_min_c, span_max_c)];
    }
  }
  return out;
}

cv::Mat1b person_mask(const LabelImage& labels) {
  if (labels.ids.size() != static_cast<std::size_t>(labels.width_px) * static_cast<std::size_t>(labels.height_px)) {
    throw std::invalid_argument("LabelImage size and data disagree");
  }
  cv::Mat1b out(labels.height_px, labels.width_px);
  const std::uint16_t* id = labels.ids.data();
  for (int v = 0; v < labels.height_px; ++v) {
    std::uint8_t* row = out[v];
    for (int u = 0; u < labels.width_px; ++u, ++id) row[u] = *id != 0 ? 255 : 0;
  }
  return out;
}

Rgb8 instance_color(int instance) {
  // Okabe & Ito's colour-blind-safe palette without black, most distinct first.
  static constexpr std::array<Rgb8, 7> kPalette{{
      {213, 94, 0},     // vermillion
      {86, 180, 233},   // sky blue
      {0, 158, 115},    // bluish green
      {230, 159, 0},    // orange
      {204, 121, 167},  // reddish purple
      {0, 114, 178},    // blue
      {240, 228, 66},   // yellow
  }};
  const int i = instance <= 0 ? 0 : (instance - 1) % static_cast<int>(kPalette.size());
  return kPalette[static_cast<std::size_t>(i)];
}

}  // namespace radar4d::render
