// The Dataset4d layout's indices, statistics and reading; needs no image library, so training and
// inference build with LibTorch and header-only libraries alone (RADAR4D_INFER_ONLY). Making a
// frame's files from labels and images is in dataset4d_frames.cpp.
#include "infer/dataset/dataset4d.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/frame_naming.hpp"
#include "core/random.hpp"
#include "infer/dataset/npy.hpp"

namespace radar4d::infer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr std::array<Split, 3> kSplits = {Split::kTrain, Split::kValidation, Split::kTest};

void write_json(const fs::path& file, const ordered_json& j) { write_file_atomically(file, j.dump(2) + "\n"); }

}  // namespace

json read_json_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string(), 0, "no such file");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  try {
    return json::parse(s.str());
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset; turn it into a line.
    const std::string text = s.str();
    const std::size_t at = std::min<std::size_t>(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    throw InputError(file.string(), line, "not valid JSON");
  }
}

namespace {

double number_at(const json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_number()) {
    throw InputError(file, 0, std::string("expected a number under '") + key + "'");
  }
  return j.at(key).get<double>();
}

double percentile(std::vector<double> sorted_values, double q) {
  if (sorted_values.empty()) return 0.0;
  std::sort(sorted_values.begin(), sorted_values.end());
  const double position = q * static_cast<double>(sorted_values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(position));
  const std::size_t hi = std::min(lo + 1, sorted_values.size() - 1);
  return sorted_values[lo] + (sorted_values[hi] - sorted_values[lo]) * (position - static_cast<double>(lo));
}

ordered_json interval_json(const ValueInterval& v) { return ordered_json{{"min", v.min}, {"max", v.max}}; }

ValueInterval interval_from(const json& j, const char* key, const std::string& file) {
  if (!j.contains(key)) throw InputError(file, 0, std::string("no '") + key + "' entry");
  return {number_at(j.at(key), "min", file), number_at(j.at(key), "max", file)};
}

}  // namespace

std::string_view to_string(Split split) {
  switch (split) {
    case Split::kTrain: return "Train";
    case Split::kValidation: return "Validation";
    case Split::kTest: return "Test";
  }
  return "?";
}

std::optional<Split> split_from_string(std::string_view name) {
  for (Split s : kSplits) {
    if (to_string(s) == name) return s;
  }
  return std::nullopt;
}

void require_stratify_tags(const std::vector<SequenceInfo>& sequences, const std::vector<std::string>& stratify_tags) {
  std::set<std::string> carried;
  for (const SequenceInfo& s : sequences)
    for (const auto& [tag, value] : s.tags) carried.insert(tag);
  for (const std::string& tag : stratify_tags) {
    if (carried.count(tag) != 0) continue;
    std::string known;
    for (const std::string& t : carried) known += (known.empty() ? "" : ", ") + t;
    throw UsageError("--stratify: no sequence has the tag '" + tag + "' (their tags: " +
                     (known.empty() ? std::string("none") : known) + ")");
  }
}

std::map<std::string, Split> assign_splits(const std::vector<SequenceInfo>& sequences, const SplitRatios& ratios,
                                           std::uint64_t seed, const std::vector<std::string>& stratify_tags) {
  const std::array<double, 3> share = {ratios.train, ratios.validation, ratios.test};
  double total = 0;
  for (double s : share) {
    if (!(s >= 0.0) || !std::isfinite(s)) throw std::invalid_argument("split ratios must be finite and non-negative");
    total += s;
  }
  if (total <= 0) throw std::invalid_argument("split ratios sum to 0");

  // Groups keyed by name, so the order the scenes were given in does not matter.
  std::map<std::string, std::pair<double, std::vector<const SequenceInfo*>>> groups;
  for (const SequenceInfo& s : sequences) {
    auto& group = groups[split_group_of(s.name, s.tags)];
    // A sequence of 0 frames still counts, so consecutive empty sequences spread over the splits.
    group.first += std::max<double>(1.0, static_cast<double>(s.frames));
    group.second.push_back(&s);
  }
  const CounterRng rng(seed, 0, RandomStream::kDatasetSplit);
  using Group = std::pair<const std::string, std::pair<double, std::vector<const SequenceInfo*>>>;
  std::vector<std::pair<std::uint64_t, const Group*>> order;
  for (const Group& g : groups) order.emplace_back(rng.bits(fnv1a64(g.first)), &g);
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first : a.second->first < b.second->first;
  });

  // The stratum of a group: its first sequence's (by name) values of the stratify tags, joined
  // by a separator no tag value holds. Without stratify tags every group is in one stratum, and
  // the rule below is the plain one.
  const auto stratum_of = [&](const Group& g) {
    const SequenceInfo* first = *std::min_element(g.second.second.begin(), g.second.second.end(),
                                                  [](const SequenceInfo* a, const SequenceInfo* b) { return a->name < b->name; });
    std::string key;
    for (const std::string& tag : stratify_tags) {
      const auto value = first->tags.find(tag);
      key += (value != first->tags.end() ? value->second : std::string()) + '\x1f';
    }
    return key;
  };
  std::array<double, 3> assigned = {0, 0, 0};
  std::map<std::string, std::array<double, 3>> assigned_in_stratum;
  std::map<std::string, Split> out;
  for (const auto& [key, group] : order) {
    (void)key;
    std::array<double, 3>& in_stratum = assigned_in_stratum[stratum_of(*group)];
    // The split whose frames are furthest below its target share: assigned / share smallest
    // (ties go to the earlier split); a split with share 0 gets nothing. Stratified, the fill is
    // that of the stratum plus that of the whole dataset: the stratum's alone would round every
    // stratum the same way (eight sequences each: 4 / 2 / 2) and pull the dataset off its ratios.
    // Unstratified the two are one fill, twice, and the rule is the plain one.
    int best = -1;
    double best_fill = std::numeric_limits<double>::infinity();
    for (int s = 0; s < 3; ++s) {
      if (share[s] <= 0) continue;
      const double fill = in_stratum[s] / share[s] + assigned[s] / share[s];
      if (fill < best_fill) {
        best_fill = fill;
        best = s;
      }
    }
    assigned[best] += group->second.first;
    in_stratum[best] += group->second.first;
    for (const SequenceInfo* sequence : group->second.second) out[sequence->name] = kSplits[static_cast<std::size_t>(best)];
  }
  return out;
}

ValueStatistics ValueStatistics::of(const std::vector<double>& values) {
  ValueStatistics s;
  if (values.empty()) return s;
  s.count = values.size();
  double sum = 0;
  s.min = values.front();
  s.max = values.front();
  for (double v : values) {
    sum += v;
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / static_cast<double>(s.count);
  for (double v : values) s.m2 += (v - s.mean) * (v - s.mean);
  return s;
}

void ValueStatistics::combine(const ValueStatistics& other) {
  if (other.count == 0) return;
  if (count == 0) {
    *this = other;
    return;
  }
  const double n_a = static_cast<double>(count), n_b = static_cast<double>(other.count);
  const double n = n_a + n_b;
  const double delta = other.mean - mean;
  mean += delta * (n_b / n);
  m2 += other.m2 + delta * delta * (n_a * n_b / n);
  count += other.count;
  min = std::min(min, other.min);
  max = std::max(max, other.max);
}

double ValueStatistics::population_std() const { return count == 0 ? 0.0 : std::sqrt(m2 / static_cast<double>(count)); }

json to_json(const FrameRecord& record) {
  json views = json::object();
  for (View view : kViews) {
    const ValueStatistics& s = record.views[static_cast<std::size_t>(view)];
    views[std::string(short_name(view))] = {{"count", s.count}, {"mean", s.mean}, {"m2", s.m2}, {"min", s.min}, {"max", s.max}};
  }
  json j{{"points", record.points},
         {"points_in_image", record.points_in_image},
         {"annotated", record.annotated},
         {"person_pixels", record.person_pixels},
         {"views", views}};
  j["observed"] = record.observed ? json(pcd_stats_json(*record.observed, std::nullopt)) : json(nullptr);
  return j;
}

FrameRecord frame_record_from_json(const json& j, const std::string& file) {
  try {
    FrameRecord r;
    r.points = j.at("points").get<std::size_t>();
    r.points_in_image = j.at("points_in_image").get<std::size_t>();
    r.annotated = j.at("annotated").get<bool>();
    r.person_pixels = j.at("person_pixels").get<std::size_t>();
    for (View view : kViews) {
      const json& v = j.at("views").at(std::string(short_name(view)));
      ValueStatistics& s = r.views[static_cast<std::size_t>(view)];
      s.count = v.at("count").get<std::uint64_t>();
      s.mean = v.at("mean").get<double>();
      s.m2 = v.at("m2").get<double>();
      s.min = v.at("min").get<double>();
      s.max = v.at("max").get<double>();
    }
    if (!j.at("observed").is_null()) r.observed = point_statistics_from_json(j.at("observed"), file);
    return r;
  } catch (const json::exception& e) {
    throw InputError(file, 0, std::string("not a frame record: ") + e.what());
  }
}

fs::path Dataset4dPaths::view_file(const std::string& sequence, const std::string& frame, View view) const {
  return root_ / sequence / (std::string(long_name(view)) + "_processed") / (frame + ".npy");
}
fs::path Dataset4dPaths::annotation_file(const std::string& sequence, const std::string& frame) const {
  return root_ / sequence / "annotations" / "dense" / frame / "elevation_azimuth.npy";
}
fs::path Dataset4dPaths::camera_image_file(const std::string& sequence, const std::string& frame) const {
  return root_ / sequence / "camera_images" / (frame + ".png");
}
fs::path Dataset4dPaths::record_file(const std::string& sequence, const std::string& frame) const {
  return bookkeeping_folder() / "frames" / sequence / (frame + ".json");
}
fs::path Dataset4dPaths::view_stats_file(View view) const {
  return root_ / (std::string(short_name(view)) + "_stats_all.json");
}

std::optional<FrameRecord> read_frame_record(const Dataset4dPaths& paths, const std::string& sequence,
                                             const std::string& frame) {
  const fs::path file = paths.record_file(sequence, frame);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  return frame_record_from_json(read_json_file(file), file.string());
}

ordered_json pcd_stats_json(const PointStatistics& stats, const std::optional<std::string>& fixed_from,
                            const std::optional<PointStatistics>& observed) {
  ordered_json j{{"range", interval_json(stats.range_m)},
                 {"power", interval_json(stats.power_db)},
                 {"doppler", interval_json(stats.doppler_mps)},
                 {"rcs", interval_json(stats.rcs_dbsm)}};
  if (fixed_from) {
    j["fixed_from"] = *fixed_from;
  }
  if (observed) {
    j["observed"] = ordered_json{{"range", interval_json(observed->range_m)},
                                 {"power", interval_json(observed->power_db)},
                                 {"doppler", interval_json(observed->doppler_mps)},
                                 {"rcs", interval_json(observed->rcs_dbsm)}};
  }
  return j;
}

PointStatistics widened(const PointStatistics& first, const PointStatistics& b) {
  PointStatistics a = first;
  auto widen = [](ValueInterval& x, const ValueInterval& y) {
    x.min = std::min(x.min, y.min);
    x.max = std::max(x.max, y.max);
  };
  widen(a.range_m, b.range_m);
  widen(a.power_db, b.power_db);
  widen(a.doppler_mps, b.doppler_mps);
  widen(a.rcs_dbsm, b.rcs_dbsm);
  return a;
}

PointStatistics point_statistics_from_json(const json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(file, 0, "expected a JSON object with range, power and doppler");
  PointStatistics s;
  s.range_m = interval_from(j, "range", file);
  s.power_db = interval_from(j, "power", file);
  s.doppler_mps = interval_from(j, "doppler", file);
  // Files from the authors' code have no RCS entry; RCS realizations then need one.
  s.rcs_dbsm = j.contains("rcs") ? interval_from(j, "rcs", file) : ValueInterval{0.0, 0.0};
  return s;
}

PointStatistics read_pcd_stats(const fs::path& file) {
  const PointStatistics s = point_statistics_from_json(read_json_file(file), file.string());
  // The projection divides by these spans.
  if (!(s.range_m.max > s.range_m.min)) throw InputError(file.string(), 0, "range max must be above range min");
  if (!(s.doppler_mps.max > s.doppler_mps.min)) throw InputError(file.string(), 0, "doppler max must be above doppler min");
  return s;
}

DatasetSummary finalize_dataset(const Dataset4dPaths& paths, const FinalizeOptions& options) {
  std::vector<SequenceInfo> sequences = options.sequences;
  std::sort(sequences.begin(), sequences.end(), [](const auto& a, const auto& b) { return a.name < b.name; });

  DatasetSummary summary;
  std::array<ValueStatistics, 5> view_stats;
  std::uint64_t person_pixels = 0, masks_with_person = 0;
  std::vector<double> points;
  std::optional<PointStatistics> observed;
  ordered_json frame_index = ordered_json::object();
  ordered_json split_index = ordered_json::object();
  ordered_json tag_index = ordered_json::object();
  for (const SequenceInfo& sequence : sequences) {
    const auto split = options.splits.find(sequence.name);
    if (split == options.splits.end()) throw std::logic_error("finalize_dataset: no split for " + sequence.name);
    ordered_json names = ordered_json::array();
    for (std::size_t f = 0; f < sequence.frames; ++f) {
      const std::string frame = frame_folder_name(static_cast<int>(f));
      const std::optional<FrameRecord> record = read_frame_record(paths, sequence.name, frame);
      if (!record) {
        throw InputError(paths.root().string(), 0,
                         "frame " + sequence.name + "/" + frame +
                             " is not finished: rerun with --resume, or finish the other shards, then merge");
      }
      names.push_back(frame);
      for (std::size_t v = 0; v < view_stats.size(); ++v) view_stats[v].combine(record->views[v]);
      if (record->annotated) {
        ++summary.annotated_frames;
        person_pixels += record->person_pixels;
        masks_with_person += record->person_pixels > 0;
      }
      points.push_back(static_cast<double>(record->points));
      if (record->observed) observed = observed ? widened(*observed, *record->observed) : *record->observed;
      summary.points_max = std::max(summary.points_max, record->points);
    }
    summary.frames += sequence.frames;
    summary.frames_by_split[split->second] += sequence.frames;
    frame_index[sequence.name] = names;
    split_index[sequence.name] = ordered_json{{"split", std::string(to_string(split->second))}};
    ordered_json tags = ordered_json::object();
    for (const auto& [key, value] : sequence.tags) tags[key] = value;
    tag_index[sequence.name] = tags;
  }
  const double mask_pixels = static_cast<double>(summary.annotated_frames) * kMaskSize * kMaskSize;
  summary.person_pixel_fraction = mask_pixels > 0 ? static_cast<double>(person_pixels) / mask_pixels : 0.0;
  summary.masks_with_person_fraction =
      summary.annotated_frames > 0 ? static_cast<double>(masks_with_person) / static_cast<double>(summary.annotated_frames) : 0.0;
  summary.points_p50 = percentile(points, 0.50);
  summary.points_p95 = percentile(points, 0.95);

  const fs::path& root = paths.root();
  write_json(root / "data_seq_ref.json", split_index);
  write_json(root / "light_dataset_frame_oriented.json", frame_index);
  PointStatistics written = options.point_stats;
  if (options.stats_fixed_from && observed) {
    written.power_db.max = observed->power_db.max;
    written.rcs_dbsm.max = observed->rcs_dbsm.max;
  }
  write_json(root / "pcd_stats.json", pcd_stats_json(written, options.stats_fixed_from, observed));
  for (View view : kViews) {
    const ValueStatistics& s = view_stats[static_cast<std::size_t>(view)];
    write_json(paths.view_stats_file(view),
               ordered_json{{"mean", s.mean}, {"std", s.population_std()}, {"min_val", s.min}, {"max_val", s.max}});
  }
  write_json(root / "ea_weights.json", ordered_json{{"background", summary.person_pixel_fraction},
                                                    {"person", 1.0 - summary.person_pixel_fraction}});
  write_json(root / "seq_tags.json", tag_index);

  ordered_json splits = ordered_json::object();
  for (Split s : kSplits) {
    std::size_t count = 0;
    for (const auto& [name, split] : options.splits) count += split == s;
    splits[std::string(to_string(s))] = ordered_json{{"sequences", count}, {"frames", summary.frames_by_split[s]}};
  }
  ordered_json stats{{"frames", summary.frames},
                     {"annotated_frames", summary.annotated_frames},
                     {"person_pixel_fraction", summary.person_pixel_fraction},
                     {"masks_with_person_fraction", summary.masks_with_person_fraction},
                     {"points_per_frame", ordered_json{{"p50", summary.points_p50},
                                                       {"p95", summary.points_p95},
                                                       {"max", summary.points_max}}},
                     {"splits", splits},
                     {"paper", ordered_json{{"frames", 67345},
                                            {"person_pixel_fraction", 0.011},
                                            {"masks_with_person_fraction", 0.61},
                                            {"points_per_frame_max", 5000}}}};
  stats["made_by"] = options.provenance;
  write_json(root / "dataset_stats.json", stats);
  return summary;
}

void remove_stale_temporaries(const fs::path& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return;
  std::vector<fs::path> stale;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_regular_file(ec) && is_temporary_path(it->path())) {
      stale.push_back(it->path());
    }
  }
  for (const fs::path& file : stale) fs::remove(file, ec);
}

Dataset4dIndex open_dataset4d(const fs::path& folder, bool require_annotations) {
  std::error_code ec;
  Dataset4dIndex index;
  if (fs::is_regular_file(folder / kDataset4dFolder / "data_seq_ref.json", ec)) {
    index.root = folder / kDataset4dFolder;
  } else if (fs::is_regular_file(folder / "data_seq_ref.json", ec)) {
    index.root = folder;
  } else {
    throw InputError(folder.string(), 0, "not a Dataset4d dataset (no data_seq_ref.json in it or in its Dataset4d folder)");
  }
  const fs::path& root = index.root;
  const fs::path split_file = root / "data_seq_ref.json";
  const json splits = read_json_file(split_file);
  if (!splits.is_object()) throw InputError(split_file.string(), 0, "expected an object of sequences");
  for (const auto& [sequence, entry] : splits.items()) {
    if (!entry.is_object() || !entry.contains("split") || !entry.at("split").is_string()) {
      throw InputError(split_file.string(), 0, "sequence '" + sequence + "' has no split");
    }
    const auto split = split_from_string(entry.at("split").get<std::string>());
    if (!split) throw InputError(split_file.string(), 0, "sequence '" + sequence + "': split must be Train, Validation or Test");
    index.splits[sequence] = *split;
  }
  const fs::path frames_file = root / "light_dataset_frame_oriented.json";
  const json frames = read_json_file(frames_file);
  if (!frames.is_object()) throw InputError(frames_file.string(), 0, "expected an object of sequences");
  for (const auto& [sequence, list] : frames.items()) {
    if (!index.splits.count(sequence)) {
      throw InputError(frames_file.string(), 0, "sequence '" + sequence + "' is not in data_seq_ref.json");
    }
    if (!list.is_array()) throw InputError(frames_file.string(), 0, "sequence '" + sequence + "': expected a list of frames");
    std::vector<std::string>& names = index.frames[sequence];
    for (const json& name : list) {
      if (!name.is_string()) throw InputError(frames_file.string(), 0, "sequence '" + sequence + "': frame names are strings");
      names.push_back(name.get<std::string>());
    }
  }
  for (const auto& [sequence, split] : index.splits) {
    (void)split;
    if (!index.frames.count(sequence)) {
      throw InputError(frames_file.string(), 0, "sequence '" + sequence + "' of data_seq_ref.json has no frame list");
    }
  }
  const Dataset4dPaths paths(root);
  for (View view : kViews) {
    const fs::path file = paths.view_stats_file(view);
    const json j = read_json_file(file);
    ValueStatistics& s = index.view_stats[static_cast<std::size_t>(view)];
    s.mean = number_at(j, "mean", file.string());
    s.min = number_at(j, "min_val", file.string());
    s.max = number_at(j, "max_val", file.string());
    index.view_std[static_cast<std::size_t>(view)] = number_at(j, "std", file.string());
  }
  index.point_stats = read_pcd_stats(root / "pcd_stats.json");
  const fs::path weights_file = root / "ea_weights.json";
  const json weights = read_json_file(weights_file);
  index.background_weight = number_at(weights, "background", weights_file.string());
  index.person_weight = number_at(weights, "person", weights_file.string());
  if (fs::is_regular_file(root / "seq_tags.json", ec)) {
    const json tags = read_json_file(root / "seq_tags.json");
    for (const auto& [sequence, entry] : tags.items()) {
      for (const auto& [key, value] : entry.items()) {
        if (value.is_string()) index.tags[sequence][key] = value.get<std::string>();
      }
    }
  }
  for (const auto& [sequence, names] : index.frames) {
    for (const std::string& frame : names) {
      for (View view : kViews) {
        const fs::path file = paths.view_file(sequence, frame, view);
        if (!fs::is_regular_file(file, ec)) throw InputError(file.string(), 0, "missing: the dataset lists this frame");
      }
      if (require_annotations) {
        const fs::path file = paths.annotation_file(sequence, frame);
        if (!fs::is_regular_file(file, ec)) throw InputError(file.string(), 0, "missing annotation of a listed frame");
      }
    }
  }
  return index;
}

Grid read_view(const Dataset4dIndex& dataset, const std::string& sequence, const std::string& frame, View view) {
  const fs::path file = Dataset4dPaths(dataset.root).view_file(sequence, frame, view);
  NpyArray<double> array = read_npy_f8(file);
  const GridShape expected = network_shape(view);
  if (array.shape.size() != 2 || array.shape[0] != static_cast<std::size_t>(expected.rows) ||
      array.shape[1] != static_cast<std::size_t>(expected.cols)) {
    throw InputError(file.string(), 0, "expected shape (" + std::to_string(expected.rows) + ", " +
                                           std::to_string(expected.cols) + ") for the " + std::string(short_name(view)) +
                                           " view");
  }
  // A NaN or infinite cell would reach the network as NaN and poison every metric silently.
  const auto bad = std::find_if(array.values.begin(), array.values.end(), [](double v) { return !std::isfinite(v); });
  if (bad != array.values.end()) {
    const auto at = static_cast<std::size_t>(bad - array.values.begin());
    throw InputError(file.string(), 0, "cell (" + std::to_string(at / static_cast<std::size_t>(expected.cols)) + ", " +
                                           std::to_string(at % static_cast<std::size_t>(expected.cols)) +
                                           ") is not a finite number");
  }
  Grid grid;
  grid.rows = expected.rows;
  grid.cols = expected.cols;
  grid.values = std::move(array.values);
  return grid;
}

std::vector<std::uint8_t> read_mask(const Dataset4dIndex& dataset, const std::string& sequence, const std::string& frame) {
  const fs::path file = Dataset4dPaths(dataset.root).annotation_file(sequence, frame);
  const NpyArray<double> array = read_npy_f8(file);
  const std::size_t pixels = static_cast<std::size_t>(kMaskSize) * kMaskSize;
  if (array.shape != std::vector<std::size_t>{2, static_cast<std::size_t>(kMaskSize), static_cast<std::size_t>(kMaskSize)}) {
    throw InputError(file.string(), 0, "expected shape (2, 128, 128)");
  }
  std::vector<std::uint8_t> mask(pixels);
  for (std::size_t i = 0; i < pixels; ++i) {
    const double background = array.values[i];
    const double person = array.values[pixels + i];
    // One-hot, as the spec's annotation is: anything else has no class to score against.
    if (!((background == 0.0 && person == 1.0) || (background == 1.0 && person == 0.0))) {
      throw InputError(file.string(), 0, "pixel (" + std::to_string(i / kMaskSize) + ", " + std::to_string(i % kMaskSize) +
                                             ") is not one-hot (background " + std::to_string(background) + ", person " +
                                             std::to_string(person) + ")");
    }
    mask[i] = person > background;
  }
  return mask;
}

}  // namespace radar4d::infer
