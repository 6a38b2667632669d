// Recorded PCD sequences (or `radar4d simulate` output) into a Dataset4d dataset
// (infer/dataset/recorded_sequences.hpp): what `radar4d project` does, and what `radar4d infer`
// does to such an input with the point statistics and realization of its checkpoint. Two passes,
// as the authors' compilation: the first reads and checks every file and collects the point
// statistics (unless they are given), the second projects and writes. Nothing is written before
// every input has been read once.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "infer/dataset/dataset4d.hpp"
#include "infer/heatmap/heatmaps.hpp"
#include "infer/io/recorded_pcd.hpp"

namespace radar4d::app {

struct RecordedProjectionRequest {
  std::filesystem::path pcd_dir;
  std::filesystem::path out;                         // the dataset goes into out/Dataset4d, new or empty
  std::optional<std::filesystem::path> calibration;  // for every sequence; else each one's calibration.yaml
  std::optional<infer::PcdLayout> layout;            // std::nullopt: recognised per file
  std::optional<infer::PointStatistics> stats;       // std::nullopt: measured in the first pass
  std::string stats_source;                          // where given stats come from, for the provenance
  infer::Realization realization = infer::Realization::kMaxPower;
  infer::SplitRatios ratios;
  std::uint64_t split_seed = 0;
  infer::RcsModel rcs;
  std::string command = "radar4d project";  // recorded in dataset_stats.json's "made_by"
};

// InputError naming the file for bad input, UsageError for an occupied output folder.
infer::DatasetSummary project_recorded_sequences(const RecordedProjectionRequest& request);

}  // namespace radar4d::app
