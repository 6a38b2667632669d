// Person-id label images as 16-bit single-channel PNG files (labels.png): the one place that
// owns the format. A pixel holds the person id (person index + 1, the radar points'
// `instance`), 0 for background; 16 bits so ids above 255 survive.
#pragma once

#include <filesystem>

#include "core/label_image.hpp"

namespace radar4d::infer {

// Written to a temporary name and renamed into place. std::invalid_argument when the image's
// size and its id count disagree or it is empty.
void write_label_png(const std::filesystem::path& file, const LabelImage& labels);

// InputError naming the file when it is missing, is not a PNG, is truncated or corrupt (chunk
// lengths and CRCs are checked before decoding), or is not 16-bit single-channel (grayscale).
LabelImage read_label_png(const std::filesystem::path& file);

}  // namespace radar4d::infer
