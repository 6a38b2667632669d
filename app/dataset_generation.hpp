// `radar4d generate`: Dataset4d datasets from scenes, one sequence per scene (heatmaps-and-
// datasets.md). Per frame: simulate, ray-cast the thermal labels and image, project the points
// into the thermal image, bin and resize the five views, write everything atomically and then the
// frame's record. The point statistics are fixed from the sensor preset before any frame is made,
// so shards of one dataset are independent; indices and statistics are written at the end
// (finalize_dataset) from the records, in a fixed order, so one run, N shards merged, and a
// killed run resumed all give the same bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "infer/dataset/dataset4d.hpp"
#include "infer/heatmap/heatmaps.hpp"

namespace radar4d::app {

struct GenerateRequest {
  std::vector<std::string> scenes;
  std::filesystem::path out;              // the dataset goes into out/Dataset4d
  std::optional<int> frames;              // per scene; default: each scene's
  std::optional<std::uint64_t> seed;      // replaces every scene's seed
  std::uint64_t split_seed = 0;           // the order sequences are dealt into splits
  infer::Realization realization = infer::Realization::kMaxPower;
  infer::SplitRatios ratios;
  std::vector<std::string> stratify;      // tags whose every value is spread over the splits
  int shard = 1;                          // this run makes share `shard` of `shard_count`
  int shard_count = 1;
  bool resume = false;                    // skip frames whose record exists
  int threads = 0;                        // 0: all cores
  bool progress = true;
};

// Checks every scene (and its meshes) before anything is written. Unsharded runs finish with the
// indices and statistics and print the statistics; shards leave that to merge_dataset().
// InputError / UsageError for bad input (nothing written), including an output folder that holds
// a dataset made from other scenes or options.
int generate_dataset(const GenerateRequest& request);

// `radar4d generate --merge DIR`: the indices and statistics once every shard has finished.
int merge_dataset(const std::filesystem::path& out);

// "TRAIN,VALIDATION,TEST" fractions (--split-ratios); UsageError unless three non-negative
// numbers with a positive sum.
infer::SplitRatios parse_split_ratios(const std::string& text);

// "K/N" with 1 ≤ K ≤ N; UsageError otherwise.
std::pair<int, int> parse_shard(const std::string& text);

// The frames [begin, end) of the dataset-wide frame order (sequences in the order given, frames
// in order) that shard k of n makes: contiguous, as even as possible.
std::pair<std::size_t, std::size_t> shard_range(std::size_t total_frames, int shard, int shard_count);

// The table `generate` and `project` print: our figures beside the paper's.
std::string summary_table(const infer::DatasetSummary& summary);

}  // namespace radar4d::app
