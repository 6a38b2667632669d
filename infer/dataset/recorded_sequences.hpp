// Recorded sequences on disk, as `radar4d project` finds them (docs/datasets.md):
//
//   PCD_DIR/<sequence>/*.pcd                    one PCD per radar frame, in file-name order
//   PCD_DIR/<sequence>/thermal/<stem>.png       optional thermal image of the frame
//   PCD_DIR/<sequence>/labels/<stem>.png        optional person image (8- or 16-bit, > 0 = person)
//   PCD_DIR/<sequence>/calibration.yaml         optional radar→thermal calibration
//
// or the output folder of `radar4d simulate` (frames/<frame>/radar.pcd, thermal.png, labels.png,
// calibration.yaml). PCD_DIR may itself be one sequence. Frames are renumbered 000000, 000001, …
// in that order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/label_image.hpp"

namespace radar4d::infer {

struct RecordedFrameFiles {
  std::string frame;  // the dataset's six-digit name
  std::filesystem::path pcd;
  std::optional<std::filesystem::path> thermal;
  std::optional<std::filesystem::path> labels;
};

struct RecordedSequence {
  std::string name;
  std::filesystem::path folder;
  std::vector<RecordedFrameFiles> frames;
  std::optional<std::filesystem::path> calibration;  // calibration.yaml in the folder
  std::map<std::string, std::string> tags;           // from a simulate folder's frame.json
};

// InputError naming `pcd_dir` when it holds no sequence, or a sequence holds no PCD file.
std::vector<RecordedSequence> find_recorded_sequences(const std::filesystem::path& pcd_dir);

// A person image as a label image: 16-bit ids or an 8-bit mask (> 0 = person); InputError naming
// the file for anything else.
LabelImage read_person_image(const std::filesystem::path& file);

}  // namespace radar4d::infer
