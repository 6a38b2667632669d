// The authors' Dataset4d layout (heatmaps-and-datasets.md), written and read: per frame the five
// processed views and the dense EA annotation as float64 .npy, the thermal image, and per dataset
// the JSON indices and statistics with exactly the public code's names and keys. The one place
// that owns the layout.
//
// Bookkeeping of our own lives in `<root>/.radar4d/`: the generation plan and one record per
// finished frame (its statistics), written last, so a frame is finished exactly when its record
// exists. Shards and resumed runs rely on that; finalize_dataset() turns the records into the
// indices and statistics, in a fixed order, so the result does not depend on how the frames were
// shared out or interrupted.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/image.hpp"
#include "core/label_image.hpp"
#include "infer/heatmap/heatmaps.hpp"

namespace radar4d::infer {

inline constexpr std::string_view kDataset4dFolder = "Dataset4d";
inline constexpr int kMaskSize = 128;  // the EA annotation is 128 × 128

enum class Split { kTrain, kValidation, kTest };
// "Train", "Validation", "Test" (data_seq_ref.json's values).
std::string_view to_string(Split split);
std::optional<Split> split_from_string(std::string_view name);

// Fractions of frames; the default is the paper's published split, 56.3 / 16.5 / 27.2 %.
struct SplitRatios {
  double train = 0.563;
  double validation = 0.165;
  double test = 0.272;
};

struct SequenceInfo {
  std::string name;
  std::size_t frames = 0;
  std::map<std::string, std::string> tags;  // environment, motion, visibility, action, ...
};

// The tag that keeps sequences together in one split: sequences with the same `group` tag (a
// scene and its twin in other weather, the points of one sweep) are one unit of the split, so
// no near-copy of a Test sequence trains. A sequence without the tag is its own group.
inline constexpr std::string_view kSplitGroupTag = "group";

// The split group of a sequence: its `group` tag, else its own name.
inline std::string split_group_of(const std::string& sequence, const std::map<std::string, std::string>& tags) {
  const auto tag = tags.find(std::string(kSplitGroupTag));
  return tag != tags.end() ? tag->second : sequence;
}

// Whole groups of sequences to splits, deterministic in `seed`: the groups are put in a seeded
// random order, then each goes to the split furthest below its share of frames (relative to its
// target), so the frame fractions approach the ratios. With three or more sequences and three
// non-zero ratios every split gets at least one group. std::invalid_argument for ratios that
// are negative or sum to 0.
//
// Stratified (`stratify_tags` not empty): a group's stratum is its values of those tags (read
// from its first sequence by name; a missing tag is the empty value), and each group goes to the
// split whose fill (assigned / share) within the group's stratum plus its fill in the whole
// dataset is smallest. So every value of the tags (every action, say) is spread over the splits
// in the ratios as far as its groups allow, the dataset keeps its ratios, and a stratum of one
// group goes where the whole dataset is shortest. Without tags it is the plain rule above.
std::map<std::string, Split> assign_splits(const std::vector<SequenceInfo>& sequences, const SplitRatios& ratios,
                                           std::uint64_t seed, const std::vector<std::string>& stratify_tags = {});

// UsageError naming the first of `stratify_tags` that no sequence carries, and the tags the
// sequences do carry: such a tag (misspelt, say) makes one stratum, so the split would silently
// be the plain deal. generate and project call it before writing anything.
void require_stratify_tags(const std::vector<SequenceInfo>& sequences, const std::vector<std::string>& stratify_tags);

// The person mask of a frame in the EA view: the thermal-frame person-id image resized to
// 512 × 512 and then to 128 × 128 with nearest-neighbour (OpenCV INTER_NEAREST); 1 where a person.
std::vector<std::uint8_t> person_mask_from_labels(const LabelImage& labels);

// The pixels of a width × height person image that person_mask_from_labels() reads (row-major
// indices, sorted): found by pushing an image of pixel indices through the same two resizes, so a
// label image filled only there gives the same mask.
std::vector<std::uint32_t> mask_source_pixels(int width_px, int height_px);

// Count, mean, M2 (sum of squared deviations), min and max of a set of values; two sets combine
// exactly as one (Chan et al.), so per-frame statistics add up to the dataset's.
struct ValueStatistics {
  std::uint64_t count = 0;
  double mean = 0.0;
  double m2 = 0.0;
  double min = 0.0;
  double max = 0.0;

  static ValueStatistics of(const std::vector<double>& values);
  void combine(const ValueStatistics& other);
  double population_std() const;
};

// What one finished frame contributes to the dataset's statistics (its record).
struct FrameRecord {
  std::size_t points = 0;            // in the point cloud
  std::size_t points_in_image = 0;   // in front of the thermal camera
  bool annotated = false;            // has an annotation (synthetic always; recorded with labels)
  std::size_t person_pixels = 0;     // of the 128 × 128 mask
  std::array<ValueStatistics, 5> views;  // by View
  std::optional<PointStatistics> observed;  // of the frame's points; none for an empty frame
};

// A JSON file; InputError naming the file (and the line of a syntax error) when it is missing
// or not JSON.
nlohmann::json read_json_file(const std::filesystem::path& file);

nlohmann::json to_json(const FrameRecord& record);
FrameRecord frame_record_from_json(const nlohmann::json& j, const std::string& file);

class Dataset4dPaths {
 public:
  // `root` is the Dataset4d folder itself.
  explicit Dataset4dPaths(std::filesystem::path root) : root_(std::move(root)) {}
  const std::filesystem::path& root() const { return root_; }

  std::filesystem::path view_file(const std::string& sequence, const std::string& frame, View view) const;
  std::filesystem::path annotation_file(const std::string& sequence, const std::string& frame) const;
  std::filesystem::path camera_image_file(const std::string& sequence, const std::string& frame) const;
  std::filesystem::path bookkeeping_folder() const { return root_ / ".radar4d"; }
  std::filesystem::path plan_file() const { return bookkeeping_folder() / "plan.json"; }
  std::filesystem::path record_file(const std::string& sequence, const std::string& frame) const;
  std::filesystem::path view_stats_file(View view) const;  // <view>_stats_all.json

 private:
  std::filesystem::path root_;
};

// Everything one frame writes. `mask` (kMaskSize² values, 1 = person) and `thermal` are optional
// (recorded sequences may lack them); the record is written last.
struct DatasetFrame {
  HeatmapSet views;  // network_shape() each
  std::optional<std::vector<std::uint8_t>> mask;
  std::optional<TemperatureImage> thermal;
  // A recorded thermal image, copied as it is (its PNG structure checked) when `thermal` is unset.
  std::optional<std::filesystem::path> thermal_png;
  std::size_t points = 0;
  std::size_t points_in_image = 0;
  std::optional<PointStatistics> observed;
};

// Writes the frame's files (each atomically) and then its record; returns the record.
FrameRecord write_dataset_frame(const Dataset4dPaths& paths, const std::string& sequence, const std::string& frame,
                                const DatasetFrame& data);

// Reads a frame's record, or std::nullopt when the frame is not finished.
std::optional<FrameRecord> read_frame_record(const Dataset4dPaths& paths, const std::string& sequence,
                                             const std::string& frame);

// pcd_stats.json: the spec's keys (range, power, doppler, each {min, max}) plus rcs, and
// "fixed_from": the sensor preset the values come from (absent when measured from the data).
// With a preset, range and Doppler spans and the power and RCS minima are the preset's (what the
// projection uses); the power and RCS maxima, which the projection never uses, are the data's.
// "observed" holds what the data reached.
nlohmann::ordered_json pcd_stats_json(const PointStatistics& stats, const std::optional<std::string>& fixed_from,
                                      const std::optional<PointStatistics>& observed = std::nullopt);
PointStatistics point_statistics_from_json(const nlohmann::json& j, const std::string& file);
// The smallest intervals holding both: min of the minima, max of the maxima, per quantity.
PointStatistics widened(const PointStatistics& a, const PointStatistics& b);
// InputError unless the range and Doppler spans are positive (the projection divides by them).
PointStatistics read_pcd_stats(const std::filesystem::path& file);

// The statistics `radar4d generate` and `project` print (heatmaps-and-datasets.md) and write to
// dataset_stats.json, beside the paper's figures.
struct DatasetSummary {
  std::size_t frames = 0;
  std::size_t annotated_frames = 0;
  double person_pixel_fraction = 0.0;       // over the annotated masks
  double masks_with_person_fraction = 0.0;  // of the annotated masks
  double points_p50 = 0, points_p95 = 0;    // linear interpolation between order statistics (NumPy's default)
  std::size_t points_max = 0;
  std::map<Split, std::size_t> frames_by_split;
};

struct FinalizeOptions {
  std::vector<SequenceInfo> sequences;
  std::map<std::string, Split> splits;
  PointStatistics point_stats;
  std::optional<std::string> stats_fixed_from;  // preset name when the point statistics were fixed
  nlohmann::ordered_json provenance;            // written into dataset_stats.json ("made_by")
};

// Writes data_seq_ref.json, light_dataset_frame_oriented.json, pcd_stats.json, the five
// <view>_stats_all.json, ea_weights.json, seq_tags.json and dataset_stats.json from the frame
// records. InputError naming the first missing frame when a frame is not finished.
DatasetSummary finalize_dataset(const Dataset4dPaths& paths, const FinalizeOptions& options);

// Removes temporaries (".<name>.tmp") a killed run left anywhere under the dataset.
void remove_stale_temporaries(const std::filesystem::path& root);

// A finished Dataset4d dataset, read back: its indices, checked against the files on disk.
struct Dataset4dIndex {
  std::filesystem::path root;
  std::map<std::string, Split> splits;                       // data_seq_ref.json
  std::map<std::string, std::vector<std::string>> frames;    // light_dataset_frame_oriented.json
  std::map<std::string, std::map<std::string, std::string>> tags;  // seq_tags.json (may be empty)
  std::array<ValueStatistics, 5> view_stats;                 // mean, std via m2, min_val, max_val
  std::array<double, 5> view_std{};                          // as written
  PointStatistics point_stats;
  double background_weight = 0, person_weight = 0;           // ea_weights.json
};

// `folder` is the Dataset4d folder or the folder holding it. InputError naming the file for a
// missing or malformed index, or a frame whose view or annotation file is missing.
Dataset4dIndex open_dataset4d(const std::filesystem::path& folder, bool require_annotations = true);

// One processed view of a frame, checked against network_shape(view).
Grid read_view(const Dataset4dIndex& dataset, const std::string& sequence, const std::string& frame, View view);
// The EA annotation (2 × 128 × 128 one-hot) as a 128 × 128 mask, 1 = person.
std::vector<std::uint8_t> read_mask(const Dataset4dIndex& dataset, const std::string& sequence, const std::string& frame);

}  // namespace radar4d::infer
