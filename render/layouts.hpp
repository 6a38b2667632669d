// Figure strips composed from panels (rendering-and-golden.md, "Layouts"):
// - figure1: one frame as camera | thermal | radar | prediction, in a row or 2×2, like the
//   paper's Fig. 1; the prediction is mask_pred.png when the frame has one, else the
//   ground-truth mask, captioned "ground truth".
// - grid: the paper's Fig. 5: one column per frame (or scenario), rows camera, thermal,
//   prediction (or ground truth), optionally radar and ground truth; each column captioned from
//   the scene tags ("Mine - Ego-motion - Clear"), rows labelled; a person's box has the same
//   color in every panel of a column.
// White background, Hershey text; the same inputs give the same bytes.
#pragma once

#include <opencv2/core.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/frame_folder.hpp"
#include "render/panels.hpp"

namespace radar4d::render {

enum class Figure1Arrangement { kRow, kTwoByTwo };

struct LayoutOptions {
  // The panels' options; unset: the renderer's options(). Every panel of a strip has the same
  // size (from the first frame when the options leave it to the camera).
  std::optional<PanelOptions> panel;
  Figure1Arrangement arrangement = Figure1Arrangement::kRow;
  bool captions = true;           // panel titles (figure1), column captions and row labels (grid)
  bool radar_row = false;         // grid: add a radar row
  bool ground_truth_row = false;  // grid: add a ground-truth row below the prediction row
  int gap_px = 4;
};

cv::Mat3b figure1_strip(PanelRenderer& renderer, const FrameData& frame, const LayoutOptions& options);

// std::invalid_argument when `frames` is empty.
cv::Mat3b grid_strip(PanelRenderer& renderer, const std::vector<FrameData>& frames, const LayoutOptions& options);

// The column caption from the scene tags: environment, motion and visibility, in that order,
// in words ("Mine - Ego-motion - Clear"; ASCII hyphens, since Hershey fonts have no em dash);
// the scene's name when it has none of those tags.
std::string scenario_caption(const FrameData& frame);

// The strip as a PNG (zlib level 6), written to a temporary name and renamed into place (its
// folder is made); InputError naming the file when it cannot be written.
void write_strip_png(const std::filesystem::path& file, const cv::Mat3b& strip);

}  // namespace radar4d::render
