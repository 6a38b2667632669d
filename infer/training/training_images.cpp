#include "infer/training/training_images.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/atomic_file.hpp"

#ifdef RADAR4D_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "infer/io/png_codec.hpp"
#else
#include "infer/io/png_stored.hpp"
#endif

namespace radar4d::infer {
namespace {

#ifdef RADAR4D_HAVE_OPENCV

// PNG bytes at the pinned compression level, written atomically (imwrite would pick the encoder
// from the temporary's name).
void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, kPngCompressionDefault})) {
    throw std::runtime_error("cannot encode " + file.string());
  }
  write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}
#endif

}  // namespace

void write_mask_png(const std::filesystem::path& file, GridShape shape, std::span<const std::uint8_t> mask) {
  if (mask.size() != static_cast<std::size_t>(shape.rows) * static_cast<std::size_t>(shape.cols) || mask.empty()) {
    throw std::invalid_argument("write_mask_png: " + file.string() + ": the mask does not have its size");
  }
  std::vector<std::uint8_t> pixels(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) pixels[i] = mask[i] ? 255 : 0;
#ifdef RADAR4D_HAVE_OPENCV
  write_png(file, cv::Mat(shape.rows, shape.cols, CV_8UC1, pixels.data()));
#else
  const std::vector<std::uint8_t> bytes = encode_png_stored(shape.cols, shape.rows, 1, pixels);
  write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
#endif
}

#ifndef RADAR4D_HAVE_OPENCV
bool write_training_curves(const std::filesystem::path&, const std::vector<CurvePoint>&, const std::vector<CurvePoint>&,
                           const std::vector<CurvePoint>&) {
  return false;
}
#else
bool write_training_curves(const std::filesystem::path& file, const std::vector<CurvePoint>& train_loss,
                           const std::vector<CurvePoint>& validation_mean_dice,
                           const std::vector<CurvePoint>& validation_person_dice) {
  constexpr int kWidth = 900, kHeight = 480;
  constexpr int kLeft = 70, kRight = 70, kTop = 50, kBottom = 50;
  const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kLossColour(180, 90, 20), kMeanColour(40, 150, 40),
      kPersonColour(30, 30, 200);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const int plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;

  std::int64_t last_step = 1;
  double max_loss = 0.0;
  for (const CurvePoint& p : train_loss) {
    last_step = std::max(last_step, p.step);
    if (std::isfinite(p.value)) max_loss = std::max(max_loss, p.value);
  }
  for (const CurvePoint& p : validation_mean_dice) last_step = std::max(last_step, p.step);
  if (!(max_loss > 0.0)) max_loss = 1.0;
  auto x_of = [&](std::int64_t step) { return kLeft + static_cast<int>(std::lround(static_cast<double>(step) / last_step * plot_w)); };
  auto y_of = [&](double fraction) {
    return kTop + plot_h - static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * plot_h));
  };

  // Grid, axes and tick labels: loss on the left, Dice on the right, steps below.
  constexpr int kTicks = 5;
  for (int i = 0; i <= kTicks; ++i) {
    const double f = static_cast<double>(i) / kTicks;
    const int y = y_of(f);
    cv::line(image, {kLeft, y}, {kLeft + plot_w, y}, kGrid, 1);
    cv::putText(image, number_text(f * max_loss), {8, y + 4}, font, 0.4, kLossColour, 1, cv::LINE_AA);
    cv::putText(image, number_text(f), {kLeft + plot_w + 8, y + 4}, font, 0.4, kMeanColour, 1, cv::LINE_AA);
    const int x = kLeft + static_cast<int>(std::lround(f * plot_w));
    const std::int64_t step = static_cast<std::int64_t>(std::llround(f * static_cast<double>(last_step)));
    cv::putText(image, std::to_string(step), {x - 10, kTop + plot_h + 18}, font, 0.4, kBlack, 1, cv::LINE_AA);
  }
  cv::rectangle(image, {kLeft, kTop}, {kLeft + plot_w, kTop + plot_h}, kBlack, 1);
  cv::putText(image, "step", {kLeft + plot_w / 2 - 15, kHeight - 12}, font, 0.45, kBlack, 1, cv::LINE_AA);

  auto polyline = [&](const std::vector<CurvePoint>& points, double scale, const cv::Scalar& colour, bool marks) {
    std::vector<cv::Point> line;
    for (const CurvePoint& p : points) {
      if (std::isfinite(p.value)) line.emplace_back(x_of(p.step), y_of(p.value / scale));
    }
    if (line.size() > 1) cv::polylines(image, line, false, colour, 1, cv::LINE_AA);
    if (marks) {
      for (const cv::Point& q : line) cv::circle(image, q, 3, colour, -1, cv::LINE_AA);
    }
  };
  polyline(train_loss, max_loss, kLossColour, false);
  polyline(validation_mean_dice, 1.0, kMeanColour, true);
  polyline(validation_person_dice, 1.0, kPersonColour, true);

  cv::putText(image, "training loss", {kLeft, 30}, font, 0.5, kLossColour, 1, cv::LINE_AA);
  cv::putText(image, "validation Dice, mean of the classes", {kLeft + 170, 30}, font, 0.5, kMeanColour, 1, cv::LINE_AA);
  cv::putText(image, "validation Dice, person", {kLeft + 520, 30}, font, 0.5, kPersonColour, 1, cv::LINE_AA);
  write_png(file, image);
  return true;
}
#endif

}  // namespace radar4d::infer
