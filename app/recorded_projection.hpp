// Recorded PCD sequences (or `radar4d simulate` output, or a ROS 1 bag, extracted first into a
// scratch folder inside the output folder) into a Dataset4d dataset
// (infer/dataset/recorded_sequences.hpp): what `radar4d project` does, and what `radar4d infer`
// does to such an input with the point statistics and realization of its checkpoint. Two passes,
// as the authors' compilation: the first reads and checks every file and collects the point
// statistics (unless they are given), the second projects and writes. Nothing is written before
// every input has been read once.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "app/bag_extraction.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/heatmap/heatmaps.hpp"
#include "infer/io/recorded_pcd.hpp"

namespace radar4d::app {

struct RecordedProjectionRequest {
  std::filesystem::path pcd_dir;                     // or a ROS 1 bag (app/bag_extraction.hpp)
  BagExtractionRequest bag;                          // its topics (bags and out are set here)
  std::filesystem::path out;                         // the dataset goes into out/Dataset4d, new or empty
  std::optional<std::filesystem::path> calibration;  // for every sequence; else each one's calibration.yaml
  std::optional<infer::PcdLayout> layout;            // std::nullopt: recognised per file
  std::optional<infer::PointStatistics> stats;       // std::nullopt: measured in the first pass
  std::string stats_source;                          // where given stats come from, for the provenance
  infer::Realization realization = infer::Realization::kMaxPower;
  infer::SplitRatios ratios;
  std::uint64_t split_seed = 0;
  std::vector<std::string> stratify;                 // tags spread over the splits (assign_splits)
  infer::RcsModel rcs;
  std::string command = "radar4d project";  // recorded in dataset_stats.json's "made_by"
};

// InputError naming the file for bad input, UsageError for an occupied output folder.
infer::DatasetSummary project_recorded_sequences(const RecordedProjectionRequest& request);

// How a checkpoint's training set was projected, from its metadata: the point statistics
// (std::nullopt when it records none; a warning says they will be measured from `measured_from`
// unless that is empty) and the realization (max-power, with a warning, when it records none).
// InputError naming `checkpoint` for malformed entries.
struct CheckpointProjection {
  std::optional<infer::PointStatistics> stats;
  std::string stats_source;
  infer::Realization realization = infer::Realization::kMaxPower;
};
CheckpointProjection checkpoint_projection(const nlohmann::json& meta, const std::string& checkpoint,
                                           const std::string& measured_from);

// Recorded input (PCD sequences or `radar4d simulate` output) projected into `out` as the
// training set of `checkpoint` was: with the point statistics and realization of its metadata
// (measured from the input, and said, when it records none), one Train split. What `radar4d
// infer` and `radar4d run` do before inference.
struct CheckpointProjectionRequest {
  std::filesystem::path input;
  std::filesystem::path checkpoint;  // named in messages
  nlohmann::json checkpoint_meta;    // its metadata (NetworkModule::describe_checkpoint)
  std::filesystem::path out;
  std::optional<std::filesystem::path> calibration;
  std::optional<infer::PcdLayout> layout;
  std::string command;  // recorded in dataset_stats.json's "made_by"
};
infer::DatasetSummary project_for_checkpoint(const CheckpointProjectionRequest& request);

// A scratch folder inside an output folder (a projected copy, predictions before they are moved
// into place), removed on construction (what a killed run left) and however the command ends.
class ScratchFolder {
 public:
  explicit ScratchFolder(std::filesystem::path folder);
  ~ScratchFolder();
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_;
};

}  // namespace radar4d::app
