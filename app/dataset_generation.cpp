#include "app/dataset_generation.hpp"

#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/parallel_pipeline.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <system_error>
#include <thread>

#include <unistd.h>

#include "app/progress.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "core/atomic_file.hpp"
#include "core/frame_naming.hpp"
#include "core/random.hpp"
#include "sim/scene/scene_loader.hpp"
#include "sim/scene/sweep_file.hpp"
#include "sim/simulator.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr int kPlanVersion = 1;

struct PlannedSequence {
  std::string name;
  std::string scene_file;
  std::unique_ptr<sim::Scene> scene;  // stable address: a Simulator keeps a reference
  int frames = 0;
  std::string scene_digest;
};

// True when `root` holds nothing but another run's setup in flight: the bookkeeping folder with
// only temporaries in it (a shard that has made the folder and not yet committed the plan).
// Shards of a Slurm array start together, so one shard may see this; it is not a foreign folder.
bool holds_only_setup_in_flight(const infer::Dataset4dPaths& paths, const fs::path& root) {
  std::error_code ec;
  for (auto it = fs::directory_iterator(root, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    if (it->path() != paths.bookkeeping_folder()) return false;
  }
  if (ec) return false;
  for (auto it = fs::directory_iterator(paths.bookkeeping_folder(), ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    if (!is_temporary_path(it->path())) return false;
  }
  return !ec || ec == std::errc::no_such_file_or_directory;
}

std::string hex_digest(std::string_view text) {
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(fnv1a64(text)));
  return out;
}

// Sequence names are folder names in the dataset: the scene file's stem, checked.
std::string sequence_name_of(const std::string& scene_file) {
  const std::string stem = fs::path(scene_file).stem().string();
  if (stem.empty() || stem.front() == '.') throw InputError(scene_file, 0, "cannot name a sequence after this file");
  for (char c : stem) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      throw InputError(scene_file, 0, "the file name makes the sequence name: use letters, digits, '_', '-' or '.'");
    }
  }
  return stem;
}

// The preset's limits, widened over every scene, fixed before any frame so shards agree:
// range [range_min, range_max], Doppler [−max, +max], power from the detection threshold up,
// RCS from the weakest detectable target at the shortest range (rcs = power − snr_ref +
// 40·log10(R / 10 m), radar-model.md step 9). Nothing is ever binned with the maxima of power
// and RCS; they start at the minima and finalize writes what the data reached.
infer::PointStatistics preset_statistics(const std::vector<PlannedSequence>& sequences, std::string* presets) {
  infer::PointStatistics s;
  bool first = true;
  std::set<std::string> names;
  for (const PlannedSequence& sequence : sequences) {
    const sim::RadarParams& p = sequence.scene->sensors.radar.params;
    names.insert(p.preset);
    const double power_min = p.threshold_db + p.power_offset_db;
    const double rcs_min = p.threshold_db - p.snr_ref_db + 40.0 * std::log10(p.range_min_m / 10.0);
    const infer::PointStatistics one{{p.range_min_m, p.range_max_m},
                                     {power_min, power_min},
                                     {-p.doppler_max_mps, p.doppler_max_mps},
                                     {rcs_min, rcs_min}};
    s = first ? one : infer::widened(s, one);
    first = false;
  }
  std::string joined;
  for (const std::string& n : names) joined += (joined.empty() ? "" : "+") + n;
  *presets = "sensor preset " + joined;
  return s;
}

ordered_json plan_json(const GenerateRequest& request, const std::vector<PlannedSequence>& sequences,
                       const infer::PointStatistics& stats, const std::string& fixed_from) {
  ordered_json list = ordered_json::array();
  for (const PlannedSequence& s : sequences) {
    ordered_json tags = ordered_json::object();
    for (const auto& [key, value] : s.scene->tags) tags[key] = value;
    list.push_back(ordered_json{{"name", s.name},
                                {"scene", s.scene_file},
                                {"scene_digest", s.scene_digest},
                                {"frames", s.frames},
                                {"seed", s.scene->seed},
                                {"tags", tags}});
  }
  ordered_json plan{{"version", kPlanVersion},
                    {"realization", std::string(infer::to_string(request.realization))},
                    {"split_seed", request.split_seed},
                    {"split_ratios", ordered_json{{"Train", request.ratios.train},
                                                  {"Validation", request.ratios.validation},
                                                  {"Test", request.ratios.test}}}};
  // Only when asked for, so the plans of datasets made before stratification still match.
  if (!request.stratify.empty()) plan["split_stratify"] = request.stratify;
  plan["point_stats"] = infer::pcd_stats_json(stats, fixed_from);
  plan["sequences"] = list;
  return plan;
}


// What finalize needs, from a plan (ours, or read back from disk by --merge).
infer::FinalizeOptions finalize_options_from_plan(const json& plan, const std::string& plan_file) {
  try {
    infer::FinalizeOptions options;
    for (const json& s : plan.at("sequences")) {
      infer::SequenceInfo info;
      info.name = s.at("name").get<std::string>();
      info.frames = s.at("frames").get<std::size_t>();
      for (const auto& [key, value] : s.at("tags").items()) info.tags[key] = value.get<std::string>();
      options.sequences.push_back(info);
    }
    infer::SplitRatios ratios;
    ratios.train = plan.at("split_ratios").at("Train").get<double>();
    ratios.validation = plan.at("split_ratios").at("Validation").get<double>();
    ratios.test = plan.at("split_ratios").at("Test").get<double>();
    std::vector<std::string> stratify;
    if (plan.contains("split_stratify")) stratify = plan.at("split_stratify").get<std::vector<std::string>>();
    options.splits = infer::assign_splits(options.sequences, ratios, plan.at("split_seed").get<std::uint64_t>(), stratify);
    options.point_stats = infer::point_statistics_from_json(plan.at("point_stats"), plan_file);
    if (plan.at("point_stats").contains("fixed_from")) {
      options.stats_fixed_from = plan.at("point_stats").at("fixed_from").get<std::string>();
    }
    options.provenance = ordered_json{{"command", "radar4d generate"},
                                      {"realization", plan.at("realization")},
                                      {"split_seed", plan.at("split_seed")},
                                      {"split_ratios", plan.at("split_ratios")}};
    if (!stratify.empty()) options.provenance["split_stratify"] = stratify;
    return options;
  } catch (const json::exception& e) {
    throw InputError(plan_file, 0, std::string("not a dataset plan: ") + e.what());
  }
}

int finalize_and_report(const infer::Dataset4dPaths& paths, const json& plan) {
  const infer::FinalizeOptions options = finalize_options_from_plan(plan, paths.plan_file().string());
  const infer::DatasetSummary summary = infer::finalize_dataset(paths, options);
  std::fputs(summary_table(summary).c_str(), stdout);
  std::fflush(stdout);
  spdlog::info("dataset ready: {}", paths.root().string());
  return 0;
}

}  // namespace

infer::SplitRatios parse_split_ratios(const std::string& text) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      std::size_t used = 0;
      values.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw UsageError("--split-ratios: '" + part + "' is not a number");
    }
  }
  if (values.size() != 3) throw UsageError("--split-ratios: expected TRAIN,VALIDATION,TEST, e.g. 0.563,0.165,0.272");
  for (double v : values) {
    if (!(v >= 0.0) || v > 1e6) throw UsageError("--split-ratios: ratios must be non-negative");
  }
  if (values[0] + values[1] + values[2] <= 0) throw UsageError("--split-ratios: ratios sum to 0");
  return {values[0], values[1], values[2]};
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 6 || !std::all_of(part.begin(), part.end(), ::isdigit)) {
      throw UsageError("--shard: expected K/N with whole numbers, got '" + text + "'");
    }
    return std::stoi(part);
  };
  if (slash == std::string::npos) throw UsageError("--shard: expected K/N, got '" + text + "'");
  const int k = number(text.substr(0, slash));
  const int n = number(text.substr(slash + 1));
  if (n < 1 || k < 1 || k > n) throw UsageError("--shard: need 1 <= K <= N, got '" + text + "'");
  return {k, n};
}

std::pair<std::size_t, std::size_t> shard_range(std::size_t total_frames, int shard, int shard_count) {
  const auto n = static_cast<std::size_t>(shard_count);
  const auto k = static_cast<std::size_t>(shard - 1);
  return {total_frames * k / n, total_frames * (k + 1) / n};
}

std::string summary_table(const infer::DatasetSummary& summary) {
  char buffer[1024];
  std::string out = "dataset statistics (the paper's real dataset in brackets)\n";
  std::snprintf(buffer, sizeof buffer, "  frames                       %zu  [67345]\n", summary.frames);
  out += buffer;
  std::snprintf(buffer, sizeof buffer, "  annotated frames             %zu\n", summary.annotated_frames);
  out += buffer;
  std::snprintf(buffer, sizeof buffer, "  person pixels of the masks   %.2f %%  [1.1 %%]\n", 100.0 * summary.person_pixel_fraction);
  out += buffer;
  std::snprintf(buffer, sizeof buffer, "  masks with a person          %.1f %%  [61 %%]\n", 100.0 * summary.masks_with_person_fraction);
  out += buffer;
  std::snprintf(buffer, sizeof buffer, "  points per frame             p50 %.0f, p95 %.0f, max %zu  [up to about 5000]\n",
                summary.points_p50, summary.points_p95, summary.points_max);
  out += buffer;
  std::string splits;
  for (const auto& [split, frames] : summary.frames_by_split) {
    std::snprintf(buffer, sizeof buffer, "%s%s %zu (%.1f %%)", splits.empty() ? "" : ", ",
                  std::string(infer::to_string(split)).c_str(), frames,
                  summary.frames > 0 ? 100.0 * static_cast<double>(frames) / static_cast<double>(summary.frames) : 0.0);
    splits += buffer;
  }
  out += "  frames by split              " + splits + "  [56.3 / 16.5 / 27.2 %]\n";
  return out;
}

int generate_dataset(const GenerateRequest& request) {
  const int threads =
      request.threads > 0 ? request.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  if (request.scenes.empty()) throw UsageError("generate: give at least one scene (or --merge DIR)");

  // 1. Every scene is read and checked before anything is written.
  std::vector<PlannedSequence> sequences;
  std::set<std::string> names;
  // `fixed_frames`: a sweep that gives its points' frames keeps them under --frames (the more
  // specific file wins), so one run can mix long library scenes with short variations.
  const auto plan_sequence = [&](PlannedSequence s, sim::Scene scene, std::optional<int> fixed_frames) {
    if (!names.insert(s.name).second) {
      throw InputError(s.scene_file, 0, "two scenes would both make sequence '" + s.name + "': rename one file");
    }
    s.scene = std::make_unique<sim::Scene>(std::move(scene));
    if (request.seed) s.scene->seed = *request.seed;
    s.frames = fixed_frames.value_or(request.frames.value_or(s.scene->frames));
    s.scene->frames = s.frames;
    s.scene_digest = hex_digest(sim::resolved_scene_yaml(*s.scene));
    sequences.push_back(std::move(s));
  };
  for (const std::string& file : request.scenes) {
    if (!sim::is_sweep_file(file)) {
      PlannedSequence s;
      s.scene_file = file;
      s.name = sequence_name_of(file);
      plan_sequence(std::move(s), sim::load_scene(file), std::nullopt);
      continue;
    }
    // A sweep file: one sequence per point, "<sweep>-01", "-02", ..., all in one split group
    // (the sweep's name unless the base scene names a group), since they are variations of one
    // scene.
    const sim::Sweep sweep = sim::load_sweep(file);
    const std::string stem = sequence_name_of(file);
    for (std::size_t p = 0; p < sweep.points.size(); ++p) {
      PlannedSequence s;
      s.scene_file = sim::point_label(sweep, p);
      s.name = stem + fmt::format("-{:02}", p + 1);
      sim::Scene scene = sim::load_scene_from_text(sweep.points[p].scene_yaml, s.scene_file, sweep.base.parent_path());
      scene.tags.try_emplace(std::string(infer::kSplitGroupTag), stem);
      plan_sequence(std::move(s), std::move(scene), sweep.frames);
    }
  }
  {
    std::vector<infer::SequenceInfo> infos;
    for (const PlannedSequence& s : sequences) infos.push_back({s.name, static_cast<std::size_t>(s.frames), s.scene->tags});
    infer::require_stratify_tags(infos, request.stratify);
  }
  std::string fixed_from;
  const infer::PointStatistics stats = preset_statistics(sequences, &fixed_from);
  const ordered_json plan = plan_json(request, sequences, stats, fixed_from);

  std::size_t total_frames = 0;
  for (const PlannedSequence& s : sequences) total_frames += static_cast<std::size_t>(s.frames);
  const auto [begin, end] = shard_range(total_frames, request.shard, request.shard_count);

  // 2. The meshes of the sequences this run touches load now (a bad mesh or a missing clip is an
  // error before any output).
  std::vector<std::unique_ptr<sim::Simulator>> simulators(sequences.size());
  {
    std::size_t first = 0;
    sim::SimulatorOptions options;
    options.caster.threads = threads;
    for (std::size_t i = 0; i < sequences.size(); ++i) {
      const std::size_t last = first + static_cast<std::size_t>(sequences[i].frames);
      if (first < end && last > begin) simulators[i] = std::make_unique<sim::Simulator>(*sequences[i].scene, options);
      first = last;
    }
  }

  // 3. The output folder: new, or the same dataset (same plan) being finished.
  const fs::path root = request.out / infer::kDataset4dFolder;
  const infer::Dataset4dPaths paths(root);
  std::error_code ec;
  const auto check_plan = [&] {
    if (infer::read_json_file(paths.plan_file()) != json::parse(plan.dump())) {
      throw UsageError(root.string() + " holds a dataset made from other scenes or options; choose another --out");
    }
  };
  if (fs::exists(paths.plan_file(), ec)) {
    check_plan();
  } else if (fs::exists(root, ec) && !fs::is_empty(root, ec) && !holds_only_setup_in_flight(paths, root)) {
    // A shard started together with this one may have committed its plan (and begun frames)
    // between the two looks; the plan decides then.
    if (!fs::exists(paths.plan_file(), ec)) {
      throw UsageError(root.string() + " is not empty and holds no radar4d dataset plan; choose another --out");
    }
    check_plan();
  }
  fs::create_directories(paths.bookkeeping_folder(), ec);
  if (ec) throw UsageError("cannot create output folder " + root.string() + ": " + ec.message());
  // An output folder we cannot write into fails here, before any frame work.
  if (!folder_takes_a_file(paths.bookkeeping_folder())) throw UsageError("cannot write into output folder " + root.string());
  // Shards of one dataset may run at once (a Slurm array), so a shard never removes temporaries
  // (they may be another shard's files in flight; a frame redone overwrites its own, and the
  // merge removes the rest), and the plan goes through a temporary of this process's own.
  if (request.shard_count == 1) infer::remove_stale_temporaries(root);
  if (!fs::exists(paths.plan_file(), ec)) {
    const fs::path temporary = paths.bookkeeping_folder() / (".plan.json." + std::to_string(::getpid()) + ".tmp");
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      out << plan.dump(2) << "\n";
      out.close();
      if (!out) {
        fs::remove(temporary, ec);
        throw UsageError("cannot write into output folder " + root.string());
      }
    }
    commit_temporary(temporary, paths.plan_file());
  }

  spdlog::info("generate: {} sequences, {} frames; this run makes frames [{}, {}) (shard {}/{}), realization {}, {} threads",
               sequences.size(), total_frames, begin, end, request.shard, request.shard_count,
               infer::to_string(request.realization), threads);

  // 4. Frames, as a two-stage pipeline: the simulator (one per sequence, frames in order, each
  // stage parallel inside) feeds a parallel stage that projects and writes, so writing one frame
  // overlaps simulating the next. Every file depends only on its frame, so the order in which the
  // writers finish changes nothing on disk.
  std::unique_ptr<Progress> progress;
  if (request.progress) progress = std::make_unique<Progress>("generate", end - begin, "frames");
  struct Work {
    std::size_t sequence = 0;
    std::string frame;
    sim::SimulatedFrame result;
    infer::DatasetFrame data;
  };
  std::vector<std::pair<std::size_t, int>> todo;
  std::size_t skipped = 0;
  {
    std::size_t global = 0;
    for (std::size_t i = 0; i < sequences.size(); ++i) {
      for (int f = 0; f < sequences[i].frames; ++f, ++global) {
        if (global < begin || global >= end) continue;
        if (request.resume && fs::exists(paths.record_file(sequences[i].name, frame_folder_name(f)), ec)) {
          ++skipped;
        } else {
          todo.emplace_back(i, f);
        }
      }
    }
  }
  struct {
    double radar_s = 0, labels_s = 0, thermal_s = 0, heatmaps_s = 0, write_s = 0;
  } timings;
  std::mutex timing_mutex;
  std::atomic<std::size_t> done{skipped};
  std::size_t next = 0;
  // The label pixels the mask reads, per sequence (the thermal resolution may differ).
  std::vector<std::vector<std::uint32_t>> mask_pixels(sequences.size());
  const auto start = std::chrono::steady_clock::now();
  tbb::parallel_pipeline(
      /*max_number_of_live_tokens=*/3,
      tbb::make_filter<void, std::shared_ptr<Work>>(
          tbb::filter_mode::serial_in_order,
          [&](tbb::flow_control& control) -> std::shared_ptr<Work> {
            if (next == todo.size()) {
              control.stop();
              return nullptr;
            }
            const auto [i, f] = todo[next++];
            auto work = std::make_shared<Work>();
            work->sequence = i;
            work->frame = frame_folder_name(f);
            sim::Simulator& simulator = *simulators[i];
            auto t = std::chrono::steady_clock::now();
            work->result = simulator.simulate(f);
            timings.radar_s += seconds_since(t);
            // Both need the world posed for this frame, so they run here, in frame order.
            t = std::chrono::steady_clock::now();
            const PinholeIntrinsics& thermal = simulator.calibration().thermal.intrinsics;
            std::vector<std::uint32_t>& sampled = mask_pixels[work->sequence];
            if (sampled.empty()) sampled = infer::mask_source_pixels(thermal.width_px, thermal.height_px);
            work->data.mask = infer::person_mask_from_labels(simulator.thermal_labels(work->result, sampled));
            timings.labels_s += seconds_since(t);
            t = std::chrono::steady_clock::now();
            work->data.thermal = simulator.thermal_image(work->result);
            timings.thermal_s += seconds_since(t);
            return work;
          }) &
          tbb::make_filter<std::shared_ptr<Work>, void>(
              tbb::filter_mode::parallel,
              [&](std::shared_ptr<Work> work) {
                const sim::Simulator& simulator = *simulators[work->sequence];
                auto t = std::chrono::steady_clock::now();
                const SensorCalibration& calibration = simulator.calibration();
                const PinholeIntrinsics& intrinsics = calibration.thermal.intrinsics;
                const std::vector<RadarPoint>& points = work->result.radar.points;
                const std::vector<infer::ProjectedPoint> projected =
                    infer::project_to_image(points, calibration.thermal_from_radar(), intrinsics);
                infer::DatasetFrame& data = work->data;
                data.views = infer::project_heatmaps(projected, stats, request.realization,
                                                     infer::ImageSize{intrinsics.width_px, intrinsics.height_px});
                data.points = points.size();
                data.points_in_image = projected.size();
                infer::PointStatisticsAccumulator observed;
                observed.add(projected);
                data.observed = observed.result();
                const double heatmaps_s = seconds_since(t);
                t = std::chrono::steady_clock::now();
                infer::write_dataset_frame(paths, sequences[work->sequence].name, work->frame, data);
                const double write_s = seconds_since(t);
                std::lock_guard<std::mutex> lock(timing_mutex);
                timings.heatmaps_s += heatmaps_s;
                timings.write_s += write_s;
                ++done;
                if (progress) progress->advance(done - skipped);
              }));
  if (progress) progress->finish();
  const double elapsed_s = seconds_since(start);
  const std::size_t made = todo.size();
  spdlog::info("generate: made {} frames in {:.1f} s ({:.1f} frames/s){}", made, elapsed_s,
               elapsed_s > 0 ? static_cast<double>(made) / elapsed_s : 0.0,
               skipped > 0 ? fmt::format(", {} already finished", skipped) : std::string());
  if (made > 0) {
    const double ms = 1000.0 / static_cast<double>(made);
    spdlog::info("generate: per frame: radar {:.1f} ms, labels {:.1f} ms, thermal image {:.1f} ms, heatmaps {:.2f} ms, "
                 "writing {:.1f} ms",
                 timings.radar_s * ms, timings.labels_s * ms, timings.thermal_s * ms, timings.heatmaps_s * ms,
                 timings.write_s * ms);
  }

  if (request.shard_count > 1) {
    spdlog::info("generate: shard {}/{} done; when every shard is, run `radar4d generate --merge {}`", request.shard,
                 request.shard_count, request.out.string());
    return 0;
  }
  infer::remove_stale_temporaries(root);
  return finalize_and_report(paths, plan);
}

int merge_dataset(const fs::path& out) {
  const fs::path root = fs::exists(out / infer::kDataset4dFolder) ? out / infer::kDataset4dFolder : out;
  const infer::Dataset4dPaths paths(root);
  std::error_code ec;
  if (!fs::is_regular_file(paths.plan_file(), ec)) {
    throw InputError(out.string(), 0, "no dataset plan (.radar4d/plan.json): not made by radar4d generate");
  }
  infer::remove_stale_temporaries(root);
  return finalize_and_report(paths, infer::read_json_file(paths.plan_file()));
}

}  // namespace radar4d::app
