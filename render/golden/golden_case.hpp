// One golden case: a folder tests/golden/<case>/ holding case.yaml and expected.png. The
// case.yaml format, strict (an unknown key, a wrong type or a value out of range is an
// InputError naming case.yaml and the line):
//
//   description: why this case exists        # optional
//   scene: scene.yaml                        # relative to the case folder; or, for grid only,
//   # scenes: [a.yaml, b.yaml]               # several scenes, one column (group) each
//   frames: 3                                # simulate this many frames; for grid also a list
//   frame: 2                                 # the frame compared (not with a list of frames)
//   # frames: [0, 2]                         # grid: the columns; frames 0..max are simulated
//   seed: 7                                  # optional, overrides the scene's
//   output: labels                           # labels | thermal | camera_panel | radar_panel
//                                            # | figure1 | grid
//   panel_width: 320                         # panels and strips only (default 320 x 256)
//   panel_height: 256
//   tolerance: {threshold: 0, max_fraction: 0, max_rms: 1.5, reason: "..."}
//
// Every key of tolerance is optional (defaults in image_compare.hpp); a threshold or a
// max_fraction above 0 needs a reason: a golden is exact unless the case says why not.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/golden/image_compare.hpp"

namespace radar4d::render {

// The largest panel side a case may ask for (the harness makes its GL context this size).
inline constexpr int kMaxGoldenPanelPx = 2048;

enum class GoldenOutput { kLabels, kThermal, kCameraPanel, kRadarPanel, kFigure1, kGrid };

// "labels", "thermal", "camera_panel", "radar_panel", "figure1", "grid".
std::string output_name(GoldenOutput output);
// How the output's image is shown in failure artifacts.
Display16 display_for(GoldenOutput output);

struct GoldenCase {
  std::string name;                    // the folder's name
  std::filesystem::path folder;
  std::filesystem::path case_file;     // folder / case.yaml
  std::filesystem::path expected_png;  // folder / expected.png (may not exist yet)
  std::string description;
  std::vector<std::filesystem::path> scenes;  // resolved, each an existing file
  int simulate_frames = 1;             // frames 0 .. simulate_frames - 1 are simulated
  std::vector<int> compared_frames;    // one frame, or the grid's list of frames
  std::optional<std::uint64_t> seed;
  GoldenOutput output = GoldenOutput::kLabels;
  int panel_width_px = 320;
  int panel_height_px = 256;
  Tolerance tolerance;
};

// Reads folder/case.yaml. InputError naming the file (and the line) when it is missing or wrong,
// or when a scene it names does not exist. Does not look at expected.png.
GoldenCase load_golden_case(const std::filesystem::path& folder);

// The case folders directly under `dir` (every subfolder is a case), sorted by name.
// InputError when dir is not a folder or holds no case.
std::vector<std::filesystem::path> golden_case_folders(const std::filesystem::path& dir);

}  // namespace radar4d::render
