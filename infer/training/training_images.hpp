// The images training and inference write (no torch): predicted masks as 8-bit PNGs and the
// training curves of a run, each written to a temporary name and renamed into place. With OpenCV
// (RADAR4D_HAVE_OPENCV, the full build) masks are zlib-compressed and the curves drawn; the
// infer-only build (RADAR4D_INFER_ONLY, no image library) writes masks in stored deflate blocks
// (infer/io/png_stored.hpp) and draws no curves.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "infer/heatmap/heatmaps.hpp"

namespace radar4d::infer {

// A mask (rows × cols, 1 = person) as an 8-bit grayscale PNG: person 255, background 0.
// std::invalid_argument when the size and the values disagree.
void write_mask_png(const std::filesystem::path& file, GridShape shape, std::span<const std::uint8_t> mask);

struct CurvePoint {
  std::int64_t step = 0;
  double value = 0.0;
};

// curves.png: the training loss (left axis) and the validation Dice, mean over the classes and
// of class person (right axis, 0 … 1), against the optimizer step. false, and nothing written,
// in a build without OpenCV.
bool write_training_curves(const std::filesystem::path& file, const std::vector<CurvePoint>& train_loss,
                           const std::vector<CurvePoint>& validation_mean_dice,
                           const std::vector<CurvePoint>& validation_person_dice);

}  // namespace radar4d::infer
