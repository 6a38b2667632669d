// radar4d project PCD_DIR|BAG --out DIR [--calib FILE]: a Dataset4d dataset from recorded PCD
// sequences or a ROS 1 bag (app/recorded_projection.hpp), with the point statistics measured or taken from
// --stats (e.g. a training set's).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "app/dataset_generation.hpp"
#include "app/recorded_projection.hpp"
#include "core/error.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/io/recorded_pcd.hpp"

namespace radar4d::app {
namespace {

struct ProjectOptions {
  std::string pcd_dir;
  std::string out = "out/project";
  std::string calib;
  std::string layout = "auto";
  std::string stats;
  std::string realization = "max-power";
  std::string split_ratios = "0.563,0.165,0.272";
  std::uint64_t split_seed = 0;
  std::vector<std::string> stratify;
  double reference_snr_db = 45.0;
  double power_offset_db = 0.0;
  std::function<void(BagExtractionRequest&)> bag_topics;
};

int run_project(const ProjectOptions& options) {
  const auto realization = infer::realization_from_string(options.realization);
  if (!realization) throw UsageError("--realization: unknown '" + options.realization + "'");
  RecordedProjectionRequest request;
  request.pcd_dir = options.pcd_dir;
  request.out = options.out;
  options.bag_topics(request.bag);
  if (!options.calib.empty()) request.calibration = options.calib;
  if (options.layout != "auto") {
    request.layout = infer::pcd_layout_from_string(options.layout);
    if (!request.layout) throw UsageError("--layout: expected auto, radar4d, sensrad or projected, got '" + options.layout + "'");
  }
  if (!options.stats.empty()) {
    request.stats = infer::read_pcd_stats(options.stats);
    request.stats_source = options.stats;
  }
  request.realization = *realization;
  request.ratios = parse_split_ratios(options.split_ratios);
  request.split_seed = options.split_seed;
  request.stratify = options.stratify;
  request.rcs.reference_snr_db = options.reference_snr_db;
  request.rcs.power_offset_db = options.power_offset_db;
  const infer::DatasetSummary summary = project_recorded_sequences(request);
  std::fputs(summary_table(summary).c_str(), stdout);
  std::fflush(stdout);
  spdlog::info("dataset ready: {}", (request.out / infer::kDataset4dFolder).string());
  return 0;
}

}  // namespace

Command add_project_command(CLI::App& app) {
  auto options = std::make_shared<ProjectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "project", "Make a Dataset4d dataset from recorded PCD sequences (one folder per sequence) or a ROS 1 bag");
  cmd->add_option("pcd_dir", options->pcd_dir,
                  "Folder of sequences (or one sequence): *.pcd files or `radar4d simulate` output; or a ROS 1 bag "
                  "(one sequence, radar clouds paired with the closest thermal image)")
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
  cmd->add_option("--stratify", options->stratify,
                  "Tags of seq_tags (e.g. environment) whose every value is spread over the splits in the ratios");
  cmd->add_option("--reference-snr-db", options->reference_snr_db,
                  "SNR of 1 m² at 10 m, to derive RCS for layouts without it")->capture_default_str();
  cmd->add_option("--power-offset-db", options->power_offset_db, "power = SNR + offset, to derive RCS")->capture_default_str();
  options->bag_topics = add_bag_topic_options(*cmd, false);
  return [options]() { return run_project(*options); };
}

}  // namespace radar4d::app
