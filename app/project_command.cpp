// radar4d project PCD_DIR --out DIR [--calib FILE]: a Dataset4d dataset from recorded PCD
// sequences (infer/dataset/recorded_sequences.hpp). Two passes, as the authors' compilation:
// the first reads and checks every file and collects the point statistics (or takes them from
// --stats, e.g. a training set's), the second projects and writes. Nothing is written before
// every input has been read once.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.hpp"
#include "app/dataset_generation.hpp"
#include "app/progress.hpp"
#include "core/error.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/dataset/recorded_sequences.hpp"
#include "infer/io/calibration_file.hpp"
#include "infer/io/png_codec.hpp"
#include "infer/io/recorded_pcd.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;

struct ProjectOptions {
  std::string pcd_dir;
  std::string out = "out/project";
  std::string calib;
  std::string layout = "auto";
  std::string stats;
  std::string realization = "max-power";
  std::string split_ratios = "0.563,0.165,0.272";
  std::uint64_t split_seed = 0;
  double reference_snr_db = 45.0;
  double power_offset_db = 0.0;
};

// The points of one frame in the thermal image, and all its points for the statistics.
struct FramePoints {
  std::vector<infer::ProjectedPoint> in_image;
  std::vector<infer::ProjectedPoint> all;  // u, v unused
  std::size_t points = 0;
};

FramePoints read_frame_points(const infer::RecordedFrameFiles& files, std::optional<infer::PcdLayout> layout,
                              const infer::RcsModel& rcs, const std::optional<infer::ThermalCalibration>& calibration) {
  const infer::RecordedFrame frame = infer::read_recorded_pcd(files.pcd, layout, rcs);
  FramePoints out;
  if (frame.layout == infer::PcdLayout::kProjected) {
    out.in_image = frame.projected_points;
    out.all = frame.projected_points;
    out.points = frame.projected_points.size();
    return out;
  }
  if (!calibration) {
    throw InputError(files.pcd.string(), 0,
                     std::string("radar-frame points (") + std::string(infer::to_string(frame.layout)) +
                         " layout) need a calibration: pass --calib FILE or put calibration.yaml in the sequence folder");
  }
  out.points = frame.radar_points.size();
  out.all.reserve(frame.radar_points.size());
  for (const RadarPoint& p : frame.radar_points) {
    out.all.push_back({0.0f, 0.0f, p.range_m, p.power_db, p.doppler_mps, p.rcs_dbsm});
  }
  out.in_image = infer::project_to_image(frame.radar_points, calibration->thermal_from_radar, calibration->intrinsics);
  return out;
}

int run_project(const ProjectOptions& options) {
  const auto realization = infer::realization_from_string(options.realization);
  if (!realization) throw UsageError("--realization: unknown '" + options.realization + "'");
  std::optional<infer::PcdLayout> layout;
  if (options.layout != "auto") {
    layout = infer::pcd_layout_from_string(options.layout);
    if (!layout) throw UsageError("--layout: expected auto, radar4d, sensrad or projected, got '" + options.layout + "'");
  }
  const infer::SplitRatios ratios = parse_split_ratios(options.split_ratios);
  infer::RcsModel rcs;
  rcs.reference_snr_db = options.reference_snr_db;
  rcs.power_offset_db = options.power_offset_db;

  const std::vector<infer::RecordedSequence> sequences = infer::find_recorded_sequences(options.pcd_dir);
  std::optional<infer::ThermalCalibration> shared_calibration;
  if (!options.calib.empty()) shared_calibration = infer::read_calibration_file(options.calib);
  std::vector<std::optional<infer::ThermalCalibration>> calibrations;
  std::size_t total_frames = 0;
  for (const infer::RecordedSequence& s : sequences) {
    if (shared_calibration) {
      calibrations.push_back(shared_calibration);
    } else if (s.calibration) {
      calibrations.push_back(infer::read_calibration_file(*s.calibration));
    } else {
      calibrations.push_back(std::nullopt);
    }
    total_frames += s.frames.size();
  }

  // Pass 1: every input read and checked; the point statistics collected.
  infer::PointStatisticsAccumulator accumulator;
  {
    Progress progress("project: reading", total_frames, "frames");
    std::size_t done = 0;
    for (std::size_t i = 0; i < sequences.size(); ++i) {
      for (const infer::RecordedFrameFiles& files : sequences[i].frames) {
        const FramePoints points = read_frame_points(files, layout, rcs, calibrations[i]);
        accumulator.add(points.all);
        if (files.thermal) (void)infer::read_png_file_checked(*files.thermal);
        if (files.labels) (void)infer::read_person_image(*files.labels);
        progress.advance(++done);
      }
    }
    progress.finish();
  }
  infer::PointStatistics stats;
  if (!options.stats.empty()) {
    stats = infer::read_pcd_stats(options.stats);
  } else {
    const auto measured = accumulator.result();
    if (!measured) throw InputError(options.pcd_dir, 0, "no valid point (range and power not 0) in any PCD file");
    stats = *measured;
    if (!(stats.range_m.max > stats.range_m.min) || !(stats.doppler_mps.max > stats.doppler_mps.min)) {
      throw InputError(options.pcd_dir, 0, "every point has the same range or the same Doppler: pass --stats FILE");
    }
  }

  // The output folder: new or empty.
  const fs::path root = fs::path(options.out) / infer::kDataset4dFolder;
  std::error_code ec;
  if (fs::exists(root, ec) && !fs::is_empty(root, ec)) {
    throw UsageError(root.string() + " already exists and is not empty; choose another --out");
  }
  fs::create_directories(root, ec);
  if (ec) throw UsageError("cannot create output folder " + root.string() + ": " + ec.message());
  const infer::Dataset4dPaths paths(root);

  // Pass 2: project and write.
  {
    Progress progress("project: writing", total_frames, "frames");
    std::size_t done = 0;
    for (std::size_t i = 0; i < sequences.size(); ++i) {
      const infer::RecordedSequence& sequence = sequences[i];
      const infer::ImageSize image = calibrations[i]
                                         ? infer::ImageSize{calibrations[i]->intrinsics.width_px, calibrations[i]->intrinsics.height_px}
                                         : infer::ImageSize{};
      for (const infer::RecordedFrameFiles& files : sequence.frames) {
        const FramePoints points = read_frame_points(files, layout, rcs, calibrations[i]);
        infer::DatasetFrame data;
        data.views = infer::project_heatmaps(points.in_image, stats, *realization, image);
        if (files.labels) data.mask = infer::person_mask_from_labels(infer::read_person_image(*files.labels));
        data.thermal_png = files.thermal;
        data.points = points.points;
        data.points_in_image = points.in_image.size();
        infer::PointStatisticsAccumulator observed;
        observed.add(points.all);
        data.observed = observed.result();
        infer::write_dataset_frame(paths, sequence.name, files.frame, data);
        progress.advance(++done);
      }
    }
    progress.finish();
  }

  infer::FinalizeOptions finalize;
  for (const infer::RecordedSequence& s : sequences) finalize.sequences.push_back({s.name, s.frames.size(), s.tags});
  finalize.splits = infer::assign_splits(finalize.sequences, ratios, options.split_seed);
  finalize.point_stats = stats;
  finalize.provenance = nlohmann::ordered_json{{"command", "radar4d project"},
                                               {"source", options.pcd_dir},
                                               {"realization", options.realization},
                                               {"stats", options.stats.empty() ? "measured (two passes)" : options.stats},
                                               {"split_seed", options.split_seed}};
  const infer::DatasetSummary summary = infer::finalize_dataset(paths, finalize);
  std::fputs(summary_table(summary).c_str(), stdout);
  std::fflush(stdout);
  spdlog::info("dataset ready: {}", root.string());
  return 0;
}

}  // namespace

Command add_project_command(CLI::App& app) {
  auto options = std::make_shared<ProjectOptions>();
  CLI::App* cmd = app.add_subcommand("project", "Make a Dataset4d dataset from recorded PCD sequences (one folder per sequence)");
  cmd->add_option("pcd_dir", options->pcd_dir, "Folder of sequences (or one sequence): *.pcd files or `radar4d simulate` output")
      ->required();
  cmd->add_option("--out", options->out, "Output folder; the dataset goes into OUT/Dataset4d")->capture_default_str();
  cmd->add_option("--calib", options->calib, "Radar-to-thermal calibration (docs/calibration.md) for radar-frame PCDs");
  cmd->add_option("--layout", options->layout, "PCD layout: auto, radar4d, sensrad or projected")->capture_default_str();
  cmd->add_option("--stats", options->stats, "Use this pcd_stats.json instead of measuring (e.g. the training set's)");
  std::string names;
  for (const std::string& n : infer::realization_names()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--realization", options->realization, "Cell value: " + names)->capture_default_str();
  cmd->add_option("--split-ratios", options->split_ratios, "Train,Validation,Test fractions of the frames")->capture_default_str();
  cmd->add_option("--split-seed", options->split_seed, "Seed of the sequence-to-split assignment")->capture_default_str();
  cmd->add_option("--reference-snr-db", options->reference_snr_db,
                  "SNR of 1 m² at 10 m, to derive RCS for layouts without it")->capture_default_str();
  cmd->add_option("--power-offset-db", options->power_offset_db, "power = SNR + offset, to derive RCS")->capture_default_str();
  return [options]() { return run_project(*options); };
}

}  // namespace radar4d::app
