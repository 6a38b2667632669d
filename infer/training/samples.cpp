#include "infer/training/samples.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

#include "core/error.hpp"
#include "core/random.hpp"

namespace radar4d::infer {
namespace {

std::size_t plane_size(GridShape shape) { return static_cast<std::size_t>(shape.rows) * static_cast<std::size_t>(shape.cols); }

// Mirrors every row of `planes` (consecutive rows × cols planes) left to right.
template <typename T>
void mirror_columns(std::span<T> planes, GridShape shape) {
  for (std::size_t row = 0; row < planes.size() / static_cast<std::size_t>(shape.cols); ++row) {
    auto begin = planes.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(shape.cols));
    std::reverse(begin, begin + shape.cols);
  }
}

// Mirrors every plane of `planes` top to bottom.
template <typename T>
void mirror_rows(std::span<T> planes, GridShape shape) {
  const std::size_t cols = static_cast<std::size_t>(shape.cols);
  const std::size_t rows = static_cast<std::size_t>(shape.rows);
  for (std::size_t plane = 0; plane < planes.size() / plane_size(shape); ++plane) {
    T* base = planes.data() + plane * plane_size(shape);
    for (std::size_t row = 0; row < rows / 2; ++row) {
      std::swap_ranges(base + row * cols, base + (row + 1) * cols, base + (rows - 1 - row) * cols);
    }
  }
}

// The views whose columns hold azimuth, and those whose rows hold elevation (the layout's
// rows × columns: EA e × a, ER e × r, ED e × d, RA r × a, DA d × a).
bool azimuth_in_columns(View view) {
  return view == View::kElevationAzimuth || view == View::kRangeAzimuth || view == View::kDopplerAzimuth;
}
bool elevation_in_rows(View view) {
  return view == View::kElevationAzimuth || view == View::kElevationRange || view == View::kElevationDoppler;
}

}  // namespace

std::vector<std::string> sequences_of_split(const Dataset4dIndex& dataset, std::string_view split) {
  std::vector<std::string> sequences;
  if (split == "all") {
    for (const auto& [name, s] : dataset.splits) sequences.push_back(name);
    return sequences;
  }
  const std::optional<Split> wanted = split_from_string(split);
  if (!wanted) throw UsageError("unknown split '" + std::string(split) + "': expected Train, Validation, Test or all");
  for (const auto& [name, s] : dataset.splits) {
    if (s == *wanted) sequences.push_back(name);
  }
  return sequences;
}

std::vector<SampleRef> list_samples(const Dataset4dIndex& dataset, const std::vector<std::string>& sequences, int frames) {
  if (frames < 1) throw std::invalid_argument("list_samples: a sample needs at least one frame");
  std::vector<SampleRef> samples;
  for (const std::string& sequence : sequences) {
    const auto found = dataset.frames.find(sequence);
    if (found == dataset.frames.end()) throw std::logic_error("list_samples: no sequence '" + sequence + "'");
    for (std::size_t last = static_cast<std::size_t>(frames) - 1; last < found->second.size(); ++last) {
      samples.push_back({sequence, last});
    }
  }
  return samples;
}

std::vector<SampleRef> split_samples(const Dataset4dIndex& dataset, std::string_view split, int frames) {
  const std::vector<std::string> sequences = sequences_of_split(dataset, split);
  if (sequences.empty()) {
    throw UsageError("--split " + std::string(split) + ": " + dataset.root.string() + " has no " + std::string(split) +
                     " sequence");
  }
  std::vector<SampleRef> samples = list_samples(dataset, sequences, frames);
  if (samples.empty()) {
    throw InputError(dataset.root.string(), 0,
                     "no sample in split " + std::string(split) + ": the network takes T = " + std::to_string(frames) +
                         " frames and no sequence has a frame with " + std::to_string(frames - 1) + " predecessors");
  }
  return samples;
}

ViewNormalisation normalisation_of(const Dataset4dIndex& dataset) {
  ViewNormalisation normalisation;
  for (View view : kViews) {
    const ValueStatistics& s = dataset.view_stats[static_cast<std::size_t>(view)];
    normalisation.by_view[static_cast<std::size_t>(view)] = {s.min, s.max};
  }
  return normalisation;
}

nlohmann::json to_json(const ViewNormalisation& normalisation) {
  nlohmann::json j = nlohmann::json::object();
  for (View view : kViews) {
    const ValueInterval& v = normalisation.by_view[static_cast<std::size_t>(view)];
    j[std::string(short_name(view))] = {{"min_val", v.min}, {"max_val", v.max}};
  }
  return j;
}

ViewNormalisation normalisation_from_json(const nlohmann::json& j, const std::string& file) {
  ViewNormalisation normalisation;
  for (View view : kViews) {
    const std::string name(short_name(view));
    if (!j.is_object() || !j.contains(name) || !j.at(name).is_object() || !j.at(name).contains("min_val") ||
        !j.at(name).contains("max_val") || !j.at(name).at("min_val").is_number() || !j.at(name).at("max_val").is_number()) {
      throw InputError(file, 0, "normalisation: expected numbers min_val and max_val for the " + name + " view");
    }
    normalisation.by_view[static_cast<std::size_t>(view)] = {j.at(name).at("min_val").get<double>(),
                                                             j.at(name).at("max_val").get<double>()};
  }
  return normalisation;
}

ViewNormalisation normalisation_for(const nlohmann::json& checkpoint_meta, const std::string& checkpoint_file,
                                    const Dataset4dIndex& dataset, const NoticeCallback& notice) {
  if (checkpoint_meta.contains("normalisation")) {
    return normalisation_from_json(checkpoint_meta.at("normalisation"), checkpoint_file);
  }
  if (notice) {
    notice(checkpoint_file + " records no normalisation: using the statistics of " + dataset.root.string());
  }
  return normalisation_of(dataset);
}

float normalised(double value, const ValueInterval& stats) {
  const double span = stats.max - stats.min;
  return static_cast<float>((value - stats.min) / (span != 0.0 ? span : 1.0));
}

SampleBatch load_batch(const Dataset4dIndex& dataset, std::span<const SampleRef> samples, int frames,
                       const ViewNormalisation& normalisation, bool with_masks) {
  SampleBatch batch;
  batch.samples.assign(samples.begin(), samples.end());
  batch.frames = frames;
  const std::size_t count = samples.size();
  const std::size_t t_count = static_cast<std::size_t>(frames);
  for (View view : kViews) {
    const std::size_t v = static_cast<std::size_t>(view);
    batch.shapes[v] = network_shape(view);
    batch.views[v].resize(count * t_count * plane_size(batch.shapes[v]));
  }
  if (with_masks) batch.masks.resize(count * plane_size(batch.mask_shape));

  // Consecutive samples share T − 1 frames: each frame is read and normalised once.
  std::map<std::pair<std::string, std::size_t>, std::array<std::vector<float>, 5>> frames_read;
  auto frame_views = [&](const std::string& sequence, std::size_t index) -> const std::array<std::vector<float>, 5>& {
    auto [it, inserted] = frames_read.try_emplace({sequence, index});
    if (inserted) {
      const std::string& frame = dataset.frames.at(sequence).at(index);
      for (View view : kViews) {
        const std::size_t v = static_cast<std::size_t>(view);
        const Grid grid = read_view(dataset, sequence, frame, view);
        std::vector<float>& plane = it->second[v];
        plane.resize(grid.values.size());
        for (std::size_t i = 0; i < plane.size(); ++i) plane[i] = normalised(grid.values[i], normalisation.by_view[v]);
      }
    }
    return it->second;
  };

  for (std::size_t b = 0; b < count; ++b) {
    const SampleRef& sample = samples[b];
    if (sample.last_frame + 1 < t_count) throw std::logic_error("load_batch: a sample needs T − 1 predecessors");
    for (std::size_t t = 0; t < t_count; ++t) {
      const auto& views = frame_views(sample.sequence, sample.last_frame + 1 - t_count + t);
      for (View view : kViews) {
        const std::size_t v = static_cast<std::size_t>(view);
        const std::size_t plane = plane_size(batch.shapes[v]);
        std::copy(views[v].begin(), views[v].end(), batch.views[v].begin() + static_cast<std::ptrdiff_t>((b * t_count + t) * plane));
      }
    }
    if (with_masks) {
      const std::vector<std::uint8_t> mask =
          read_mask(dataset, sample.sequence, dataset.frames.at(sample.sequence).at(sample.last_frame));
      std::copy(mask.begin(), mask.end(), batch.masks.begin() + static_cast<std::ptrdiff_t>(b * plane_size(batch.mask_shape)));
    }
  }
  return batch;
}

SampleFlips draw_flips(FlipMode mode, std::uint64_t seed, std::int64_t epoch, std::uint64_t sample) {
  if (mode == FlipMode::kNone) return {};
  const CounterRng rng(seed, static_cast<std::uint64_t>(epoch), RandomStream::kTrainingFlips);
  return {rng.uniform(sample, 0) < 0.5, rng.uniform(sample, 1) < 0.5};
}

void apply_flips(SampleBatch& batch, std::size_t index, FlipMode mode, SampleFlips flips) {
  if (index >= batch.size()) throw std::out_of_range("apply_flips: no such sample in the batch");
  if (mode == FlipMode::kNone) return;
  const bool physical = mode == FlipMode::kPhysical;
  for (View view : kViews) {
    const std::size_t v = static_cast<std::size_t>(view);
    const std::size_t sample_values = static_cast<std::size_t>(batch.frames) * plane_size(batch.shapes[v]);
    const std::span<float> planes(batch.views[v].data() + index * sample_values, sample_values);
    if (flips.horizontal && (!physical || azimuth_in_columns(view))) mirror_columns(planes, batch.shapes[v]);
    if (flips.vertical && (!physical || elevation_in_rows(view))) mirror_rows(planes, batch.shapes[v]);
  }
  // The mask is in the EA view: columns are azimuth and rows elevation in both modes.
  if (!batch.masks.empty()) {
    const std::size_t mask_values = plane_size(batch.mask_shape);
    const std::span<std::uint8_t> mask(batch.masks.data() + index * mask_values, mask_values);
    if (flips.horizontal) mirror_columns(mask, batch.mask_shape);
    if (flips.vertical) mirror_rows(mask, batch.mask_shape);
  }
}

std::vector<BatchRange> make_batches(std::span<const SampleRef> samples, int batch_size) {
  if (batch_size < 1) throw std::invalid_argument("make_batches: the batch size must be at least 1");
  std::vector<BatchRange> batches;
  std::size_t begin = 0;
  while (begin < samples.size()) {
    std::size_t end = begin + 1;
    while (end < samples.size() && end - begin < static_cast<std::size_t>(batch_size) &&
           samples[end].sequence == samples[begin].sequence) {
      ++end;
    }
    batches.push_back({begin, end});
    begin = end;
  }
  return batches;
}

std::vector<std::size_t> batch_order(std::size_t count, std::uint64_t seed, std::int64_t epoch) {
  std::vector<std::size_t> order(count);
  for (std::size_t i = 0; i < count; ++i) order[i] = i;
  const CounterRng rng(seed, static_cast<std::uint64_t>(epoch), RandomStream::kTrainingBatchOrder);
  for (std::size_t i = count; i > 1; --i) {
    const std::size_t j = std::min(i - 1, static_cast<std::size_t>(rng.uniform(i - 1) * static_cast<double>(i)));
    std::swap(order[i - 1], order[j]);
  }
  return order;
}

}  // namespace radar4d::infer
