#include "infer/io/label_png.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "infer/io/png_codec.hpp"

namespace radar4d::infer {

void write_label_png(const std::filesystem::path& file, const LabelImage& labels) {
  if (labels.width_px <= 0 || labels.height_px <= 0 ||
      labels.ids.size() != static_cast<size_t>(labels.width_px) * static_cast<size_t>(labels.height_px)) {
    throw std::invalid_argument("label image of " + std::to_string(labels.width_px) + "x" +
                                std::to_string(labels.height_px) + " px holds " + std::to_string(labels.ids.size()) +
                                " ids, cannot write " + file.string());
  }
  write_gray16_png(file, labels.width_px, labels.height_px, labels.ids);
}

LabelImage read_label_png(const std::filesystem::path& file) {
  Gray16Pixels pixels = read_gray16_png(file, "label image");
  LabelImage labels;
  labels.width_px = pixels.width_px;
  labels.height_px = pixels.height_px;
  labels.ids = std::move(pixels.samples);
  return labels;
}

}  // namespace radar4d::infer
