// The samples of a Dataset4d split as the TMVA4D networks see them: which frames make a sample
// (heatmaps-and-datasets.md, "Temporal stacking"), how a sample is loaded and normalised
// ("Normalisation"), how training mirrors it (tmva4d.md, "Training"), and how samples are cut
// into batches that never mix sequences. Torch-free: training, evaluation and inference turn a
// SampleBatch into tensors (infer/training/batch_tensors.hpp).
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "infer/dataset/dataset4d.hpp"
#include "infer/heatmap/heatmaps.hpp"
#include "infer/model/network_module.hpp"

namespace radar4d::infer {

// Frame `last_frame` (an index into Dataset4dIndex::frames[sequence]) with its T − 1
// predecessors, oldest first.
struct SampleRef {
  std::string sequence;
  std::size_t last_frame = 0;
  bool operator==(const SampleRef&) const = default;
};

// The sequences a split selector names, sorted: "Train", "Validation" or "Test" (possibly
// none), or "all". UsageError for any other selector.
std::vector<std::string> sequences_of_split(const Dataset4dIndex& dataset, std::string_view split);

// Every sample of `sequences`, in the order given and frame order within each: frames
// T − 1 … n − 1 of a sequence of n frames (a sequence shorter than T gives none).
std::vector<SampleRef> list_samples(const Dataset4dIndex& dataset, const std::vector<std::string>& sequences, int frames);
// The samples of split selector `split` for a network taking `frames` frames: UsageError when the
// split holds no sequence, InputError naming the dataset when its sequences are too short for T.
std::vector<SampleRef> split_samples(const Dataset4dIndex& dataset, std::string_view split, int frames);

// Per view the min_val and max_val of <view>_stats_all.json; the model input is
// (x − min_val) / (max_val − min_val), not clipped.
struct ViewNormalisation {
  std::array<ValueInterval, 5> by_view;  // indexed by View
};
ViewNormalisation normalisation_of(const Dataset4dIndex& dataset);
// {"ea": {"min_val": ..., "max_val": ...}, "er": ..., ...}: the public code's keys, by short_name.
nlohmann::json to_json(const ViewNormalisation& normalisation);
// InputError naming `file` unless every view has numeric min_val and max_val.
ViewNormalisation normalisation_from_json(const nlohmann::json& j, const std::string& file);
// The normalisation a network was trained with: its checkpoint's "normalisation" (so new data
// is scaled as the training set was), else, for checkpoints without one (imported from
// PyTorch), the dataset's own statistics, said through `notice`. InputError naming
// `checkpoint_file` for a malformed entry.
ViewNormalisation normalisation_for(const nlohmann::json& checkpoint_meta, const std::string& checkpoint_file,
                                    const Dataset4dIndex& dataset, const NoticeCallback& notice);
// (x − min_val) / (max_val − min_val) in float32. A view whose max_val equals its min_val (no
// value ever left the empty cell) is divided by 1 instead, which keeps it all zeros where the
// formula would give NaN.
float normalised(double value, const ValueInterval& stats);

// B samples: each view (B, T, rows, cols) float32 in C order, T oldest first, and the masks
// (B, rows, cols), 1 = person. The shapes are carried so that flips work on any size.
struct SampleBatch {
  std::vector<SampleRef> samples;
  int frames = 0;
  std::array<GridShape, 5> shapes;          // by View
  std::array<std::vector<float>, 5> views;  // by View
  GridShape mask_shape{kMaskSize, kMaskSize};
  std::vector<std::uint8_t> masks;          // empty when loaded without masks
  std::size_t size() const { return samples.size(); }
};

// Reads the samples' views (each frame once, however many samples share it) and, with
// `with_masks`, their last frame's mask. InputError naming the file for a missing or malformed one.
SampleBatch load_batch(const Dataset4dIndex& dataset, std::span<const SampleRef> samples, int frames,
                       const ViewNormalisation& normalisation, bool with_masks);

// The two mirrors of one sample, each drawn with p = 0.5. Under FlipMode::kPhysical `horizontal`
// mirrors the azimuth axis (EA, RA, DA and mask columns) and `vertical` the elevation axis (EA,
// ER, ED and mask rows); under kReference they mirror the columns, respectively the rows, of
// every view and of the mask, as the public code's HFlip and VFlip do.
struct SampleFlips {
  bool horizontal = false;
  bool vertical = false;
  bool operator==(const SampleFlips&) const = default;
};
// A pure function of (seed, epoch, sample): the same whatever the batch order, thread count or
// whether the run was resumed. Always no flips under FlipMode::kNone.
SampleFlips draw_flips(FlipMode mode, std::uint64_t seed, std::int64_t epoch, std::uint64_t sample);
// Mirrors sample `index` of `batch` in place.
void apply_flips(SampleBatch& batch, std::size_t index, FlipMode mode, SampleFlips flips);

// A run of consecutive samples [begin, end) of one list.
struct BatchRange {
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t size() const { return end - begin; }
  bool operator==(const BatchRange&) const = default;
};
// `samples` (as list_samples gives them) cut into batches of `batch_size` consecutive samples of
// one sequence; a sequence's last batch may be smaller, and no batch holds two sequences.
// std::invalid_argument unless batch_size ≥ 1.
std::vector<BatchRange> make_batches(std::span<const SampleRef> samples, int batch_size);
// The order an epoch takes `count` batches in: a permutation of 0 … count − 1 (Fisher–Yates on
// counter-based draws), a pure function of (seed, epoch).
std::vector<std::size_t> batch_order(std::size_t count, std::uint64_t seed, std::int64_t epoch);

}  // namespace radar4d::infer
