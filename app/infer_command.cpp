// radar4d infer INPUT --checkpoint CKPT --out DIR: predicted masks and class probabilities
// (infer/training/inference.hpp has the layout). INPUT is a Dataset4d dataset (or the folder
// holding one), or recorded PCD sequences / `radar4d simulate` output: those are first projected
// (app/recorded_projection.hpp) with the checkpoint's point statistics and realization, so new
// data is binned exactly as the training set was, into DIR/.radar4d-projected, removed afterwards.
// The infer-only build (RADAR4D_INFER_ONLY) has no PCD or image readers: Dataset4d input only.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include "app/commands.hpp"
#include "app/run_options.hpp"
#ifndef RADAR4D_INFER_ONLY
#include "app/recorded_projection.hpp"
#endif
#include "core/error.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/model/network_module.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;

struct InferOptions {
  infer::InferRequest request;
  std::string input;
  std::string checkpoint;
  std::string out;
  std::string calib;
  std::string layout = "auto";
};

bool is_dataset4d(const fs::path& folder) {
  std::error_code ec;
  return fs::is_regular_file(folder / "data_seq_ref.json", ec) ||
         fs::is_regular_file(folder / infer::kDataset4dFolder / "data_seq_ref.json", ec);
}

int run_infer(InferOptions& options) {
  infer::InferRequest& request = options.request;
  request.checkpoint = options.checkpoint;
  request.out = options.out;
#ifndef RADAR4D_INFER_ONLY
  std::optional<ScratchFolder> projected;
#endif
  if (is_dataset4d(options.input)) {
    if (!options.calib.empty() || options.layout != "auto") {
      throw UsageError("--calib and --layout apply to recorded PCD input, not to the Dataset4d " + options.input);
    }
    request.dataset = options.input;
  } else {
    if (request.split != "all") throw UsageError("--split applies to Dataset4d input; " + options.input + " is not one");
    std::error_code ec;
    if (!fs::is_directory(options.input, ec)) {
      throw InputError(options.input, 0, "no such folder (expected a Dataset4d dataset, PCD sequences or radar4d simulate output)");
    }
#ifdef RADAR4D_INFER_ONLY
    throw InputError(options.input, 0,
                     "not a Dataset4d dataset; this infer-only build reads no PCD sequences (project them with a "
                     "full build's radar4d project, or with radar4d infer there)");
#else
    projected.emplace(request.out / ".radar4d-projected");
    CheckpointProjectionRequest projection{options.input, options.checkpoint,
                                           infer::network_module().describe_checkpoint(options.checkpoint).meta,
                                           projected->folder(), std::nullopt, std::nullopt, "radar4d infer"};
    if (!options.calib.empty()) projection.calibration = options.calib;
    if (options.layout != "auto") {
      projection.layout = infer::pcd_layout_from_string(options.layout);
      if (!projection.layout) throw UsageError("--layout: expected auto, radar4d, sensrad or projected, got '" + options.layout + "'");
    }
    project_for_checkpoint(projection);
    request.dataset = projected->folder();
#endif
  }
  RunReporter reporter(request.run, "infer", "frames");
  const infer::InferResult result = infer::network_module().infer(request);
  reporter.finish();
  std::printf("%lld frames predicted into %s (network %.1f ms per frame)\n", static_cast<long long>(result.frames),
              request.out.string().c_str(), result.milliseconds_per_frame);
  std::fflush(stdout);
  return 0;
}

}  // namespace

Command add_infer_command(CLI::App& app) {
  auto options = std::make_shared<InferOptions>();
  infer::InferRequest& r = options->request;
  CLI::App* cmd = app.add_subcommand(
      "infer", "Predicted masks (PNG) and class probabilities (.npy) of a checkpoint on a dataset or recorded sequences");
  cmd->add_option("input", options->input,
                  "Dataset4d folder (or the folder holding it), PCD sequences, or radar4d simulate output")
      ->required();
  cmd->add_option("--checkpoint", options->checkpoint, "Native checkpoint")->required();
  cmd->add_option("--out", options->out, "Output folder: OUT/<sequence>/<frame>.mask.png and .probs.npy")->required();
  cmd->add_option("--split", r.split, "Train, Validation, Test or all (Dataset4d input)")->capture_default_str();
  cmd->add_option("--calib", options->calib, "Radar-to-thermal calibration for radar-frame PCDs (recorded input)");
  cmd->add_option("--layout", options->layout, "PCD layout of recorded input: auto, radar4d, sensrad or projected")
      ->capture_default_str();
  cmd->add_option("--batch", r.batch_size, "Samples per batch")->capture_default_str();
  add_threshold_option(*cmd, r.person_threshold, r.argmax_only);
  add_run_options(*cmd, r.run);
  return [options]() { return run_infer(*options); };
}

}  // namespace radar4d::app
