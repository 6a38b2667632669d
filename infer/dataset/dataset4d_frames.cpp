// Making one Dataset4d frame's files: the person mask from a label image (OpenCV's nearest-
// neighbour resizes, as the authors' compilation) and the frame's .npy views, annotation and
// thermal image. Needs OpenCV, so it is not part of the infer-only build.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/atomic_file.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/dataset/npy.hpp"
#include "infer/io/image_png.hpp"
#include "infer/io/png_codec.hpp"

namespace radar4d::infer {

namespace fs = std::filesystem;

std::vector<std::uint8_t> person_mask_from_labels(const LabelImage& labels) {
  if (labels.width_px <= 0 || labels.height_px <= 0 ||
      labels.ids.size() != static_cast<std::size_t>(labels.width_px) * labels.height_px) {
    throw std::invalid_argument("person_mask_from_labels: empty or inconsistent label image");
  }
  const cv::Mat ids(labels.height_px, labels.width_px, CV_16UC1, const_cast<std::uint16_t*>(labels.ids.data()));
  cv::Mat square, small;
  cv::resize(ids, square, cv::Size(512, 512), 0, 0, cv::INTER_NEAREST);
  cv::resize(square, small, cv::Size(kMaskSize, kMaskSize), 0, 0, cv::INTER_NEAREST);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(kMaskSize) * kMaskSize);
  for (int r = 0; r < kMaskSize; ++r) {
    for (int c = 0; c < kMaskSize; ++c) mask[static_cast<std::size_t>(r) * kMaskSize + c] = small.at<std::uint16_t>(r, c) > 0;
  }
  return mask;
}

std::vector<std::uint32_t> mask_source_pixels(int width_px, int height_px) {
  if (width_px <= 0 || height_px <= 0) throw std::invalid_argument("mask_source_pixels: empty image");
  cv::Mat index(height_px, width_px, CV_32SC1);
  for (int r = 0; r < height_px; ++r) {
    for (int c = 0; c < width_px; ++c) index.at<std::int32_t>(r, c) = r * width_px + c;
  }
  cv::Mat square, small;
  cv::resize(index, square, cv::Size(512, 512), 0, 0, cv::INTER_NEAREST);
  cv::resize(square, small, cv::Size(kMaskSize, kMaskSize), 0, 0, cv::INTER_NEAREST);
  std::vector<std::uint32_t> pixels;
  for (int r = 0; r < kMaskSize; ++r) {
    for (int c = 0; c < kMaskSize; ++c) pixels.push_back(static_cast<std::uint32_t>(small.at<std::int32_t>(r, c)));
  }
  std::sort(pixels.begin(), pixels.end());
  pixels.erase(std::unique(pixels.begin(), pixels.end()), pixels.end());
  return pixels;
}

FrameRecord write_dataset_frame(const Dataset4dPaths& paths, const std::string& sequence, const std::string& frame,
                                const DatasetFrame& data) {
  FrameRecord record;
  record.points = data.points;
  record.points_in_image = data.points_in_image;
  record.observed = data.observed;
  for (View view : kViews) {
    const Grid& grid = data.views[view];
    const GridShape expected = network_shape(view);
    if (grid.rows != expected.rows || grid.cols != expected.cols) {
      throw std::logic_error("write_dataset_frame: view " + std::string(short_name(view)) + " is " +
                             std::to_string(grid.rows) + "x" + std::to_string(grid.cols));
    }
    const fs::path file = paths.view_file(sequence, frame, view);
    fs::create_directories(file.parent_path());
    write_npy(file, {static_cast<std::size_t>(grid.rows), static_cast<std::size_t>(grid.cols)}, grid.values);
    record.views[static_cast<std::size_t>(view)] = ValueStatistics::of(grid.values);
  }
  if (data.mask) {
    const std::vector<std::uint8_t>& mask = *data.mask;
    const std::size_t pixels = static_cast<std::size_t>(kMaskSize) * kMaskSize;
    if (mask.size() != pixels) throw std::logic_error("write_dataset_frame: mask is not 128x128");
    std::vector<double> one_hot(2 * pixels);
    for (std::size_t i = 0; i < pixels; ++i) {
      const bool person = mask[i] != 0;
      one_hot[i] = person ? 0.0 : 1.0;
      one_hot[pixels + i] = person ? 1.0 : 0.0;
      record.person_pixels += person;
    }
    const fs::path file = paths.annotation_file(sequence, frame);
    fs::create_directories(file.parent_path());
    write_npy(file, {2, static_cast<std::size_t>(kMaskSize), static_cast<std::size_t>(kMaskSize)}, one_hot);
    record.annotated = true;
  }
  if (data.thermal) {
    const fs::path file = paths.camera_image_file(sequence, frame);
    fs::create_directories(file.parent_path());
    write_temperature_png(file, *data.thermal);
  } else if (data.thermal_png) {
    const std::vector<unsigned char> bytes = read_png_file_checked(*data.thermal_png);
    const fs::path file = paths.camera_image_file(sequence, frame);
    fs::create_directories(file.parent_path());
    write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  }
  const fs::path record_path = paths.record_file(sequence, frame);
  fs::create_directories(record_path.parent_path());
  write_file_atomically(record_path, to_json(record).dump() + "\n");
  return record;
}

}  // namespace radar4d::infer
