#include "app/recorded_projection.hpp"

#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "app/progress.hpp"
#include "core/error.hpp"
#include "infer/dataset/recorded_sequences.hpp"
#include "infer/io/calibration_file.hpp"
#include "infer/io/png_codec.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;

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

// The thermal image the points are projected into: the calibration's, else the paper's 640 × 512
// (pre-projected points carry their pixel coordinates).
infer::ImageSize image_size_of(const std::optional<infer::ThermalCalibration>& calibration) {
  return calibration ? infer::ImageSize{calibration->intrinsics.width_px, calibration->intrinsics.height_px}
                     : infer::ImageSize{};
}

}  // namespace

infer::DatasetSummary project_recorded_sequences(const RecordedProjectionRequest& request) {
  // A ROS 1 bag becomes one recorded sequence (named after it) in a scratch folder first: every
  // message is then read and checked before the dataset folder is touched, as PCD input is.
  std::optional<ScratchFolder> extracted;
  fs::path pcd_dir = request.pcd_dir;
  std::error_code bag_ec;
  if (fs::is_regular_file(request.pcd_dir, bag_ec)) {
    const fs::path root = request.out / infer::kDataset4dFolder;
    if (fs::exists(root, bag_ec) && !fs::is_empty(root, bag_ec)) {
      throw UsageError(root.string() + " already exists and is not empty; choose another --out");
    }
    extracted.emplace(request.out / ".radar4d-bag");
    BagExtractionRequest bag = request.bag;
    bag.bags = {request.pcd_dir};
    bag.out = extracted->folder();
    bag.topics.camera.clear();  // a dataset has no use for the color images
    bag.camera_required = false;
    extract_bags(bag);
    pcd_dir = extracted->folder();
  }
  const std::vector<infer::RecordedSequence> sequences = infer::find_recorded_sequences(pcd_dir);
  std::vector<infer::SequenceInfo> infos;
  for (const infer::RecordedSequence& s : sequences) infos.push_back({s.name, s.frames.size(), s.tags});
  infer::require_stratify_tags(infos, request.stratify);
  std::optional<infer::ThermalCalibration> shared_calibration;
  if (request.calibration) shared_calibration = infer::read_calibration_file(*request.calibration);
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
      const infer::ImageSize image = image_size_of(calibrations[i]);
      for (const infer::RecordedFrameFiles& files : sequences[i].frames) {
        const FramePoints points = read_frame_points(files, request.layout, request.rcs, calibrations[i]);
        accumulator.add(points.all);
        if (files.thermal) (void)infer::read_png_file_checked(*files.thermal);
        if (files.labels) {
          // The mask is the label image resized to 128 × 128: one of another size than the image
          // the points are projected into would put the people somewhere else.
          const LabelImage labels = infer::read_person_image(*files.labels);
          if (labels.width_px != image.width_px || labels.height_px != image.height_px) {
            throw InputError(files.labels->string(), 0,
                             "is " + std::to_string(labels.width_px) + "x" + std::to_string(labels.height_px) +
                                 " but the points are projected into a " + std::to_string(image.width_px) + "x" +
                                 std::to_string(image.height_px) + " thermal image" +
                                 (calibrations[i] ? " (the calibration's)" : " (the projected layout's)"));
          }
        }
        progress.advance(++done);
      }
    }
    progress.finish();
  }
  infer::PointStatistics stats;
  if (request.stats) {
    stats = *request.stats;
  } else {
    const auto measured = accumulator.result();
    if (!measured) throw InputError(request.pcd_dir.string(), 0, "no valid point (range and power not 0) in any PCD file");
    stats = *measured;
    if (!(stats.range_m.max > stats.range_m.min) || !(stats.doppler_mps.max > stats.doppler_mps.min)) {
      throw InputError(request.pcd_dir.string(), 0, "every point has the same range or the same Doppler: pass --stats FILE");
    }
  }

  // The output folder: new or empty.
  const fs::path root = request.out / infer::kDataset4dFolder;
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
      const infer::ImageSize image = image_size_of(calibrations[i]);
      for (const infer::RecordedFrameFiles& files : sequence.frames) {
        const FramePoints points = read_frame_points(files, request.layout, request.rcs, calibrations[i]);
        infer::DatasetFrame data;
        data.views = infer::project_heatmaps(points.in_image, stats, request.realization, image);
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
  finalize.sequences = infos;
  finalize.splits = infer::assign_splits(finalize.sequences, request.ratios, request.split_seed, request.stratify);
  finalize.point_stats = stats;
  finalize.provenance = nlohmann::ordered_json{{"command", request.command},
                                               {"source", request.pcd_dir.string()},
                                               {"realization", std::string(infer::to_string(request.realization))},
                                               {"stats", request.stats ? request.stats_source : "measured (two passes)"},
                                               {"split_seed", request.split_seed}};
  if (!request.stratify.empty()) finalize.provenance["split_stratify"] = request.stratify;
  return infer::finalize_dataset(paths, finalize);
}

}  // namespace radar4d::app

namespace radar4d::app {

CheckpointProjection checkpoint_projection(const nlohmann::json& meta, const std::string& checkpoint,
                                           const std::string& measured_from) {
  CheckpointProjection settings;
  if (meta.contains("pcd_stats")) {
    settings.stats = infer::point_statistics_from_json(meta.at("pcd_stats"), checkpoint);
    settings.stats_source = "checkpoint " + checkpoint;
  } else if (!measured_from.empty()) {
    spdlog::warn("{} records no point statistics: measuring them from {}", checkpoint, measured_from);
  }
  if (meta.contains("realization") && meta.at("realization").is_string()) {
    const std::string name = meta.at("realization").get<std::string>();
    const auto realization = infer::realization_from_string(name);
    if (!realization) throw InputError(checkpoint, 0, "unknown realization '" + name + "' in the metadata");
    settings.realization = *realization;
  } else {
    spdlog::warn("{} records no realization: projecting with {}", checkpoint, infer::to_string(settings.realization));
  }
  return settings;
}

infer::DatasetSummary project_for_checkpoint(const CheckpointProjectionRequest& request) {
  const std::string checkpoint = request.checkpoint.string();
  const nlohmann::json& meta = request.checkpoint_meta;
  RecordedProjectionRequest projection;
  projection.pcd_dir = request.input;
  projection.out = request.out;
  projection.command = request.command;
  projection.calibration = request.calibration;
  projection.layout = request.layout;
  const CheckpointProjection settings = checkpoint_projection(meta, checkpoint, request.input.string());
  projection.stats = settings.stats;
  projection.stats_source = settings.stats_source;
  projection.realization = settings.realization;
  projection.ratios = {1.0, 0.0, 0.0};
  return project_recorded_sequences(projection);
}

ScratchFolder::ScratchFolder(std::filesystem::path folder) : folder_(std::move(folder)) {
  std::error_code ec;
  std::filesystem::remove_all(folder_, ec);
}

ScratchFolder::~ScratchFolder() {
  std::error_code ec;
  std::filesystem::remove_all(folder_, ec);
}

}  // namespace radar4d::app
