// radar4d run [SCENE] [--out DIR] [--frames N] [--checkpoint CKPT]: the main job. Simulates the
// scene (DIR/frames/<000000>/ as `radar4d simulate` writes them), projects the frames as the
// checkpoint's training set was (app/recorded_projection.hpp), predicts each frame's person mask
// (DIR/frames/<frame>/mask_pred.png and probs.npy), scores the predictions against the simulated
// ground truth (DIR/metrics.json, the paper's metrics) and renders DIR/strip.png: figure1 when one
// frame has a prediction, else a grid over up to six of them with a ground-truth row.
//
// A network taking T frames predicts frames T − 1 … N − 1 (each from itself and its T − 1
// predecessors); the first T − 1 frames have no prediction and are not scored.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.hpp"
#include "app/data_paths.hpp"
#include "app/recorded_projection.hpp"
#include "app/run_options.hpp"
#include "app/simulation_output.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/frame_naming.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/io/png_codec.hpp"
#include "infer/metrics/segmentation_metrics.hpp"
#include "infer/model/network_module.hpp"
#include "render/frame_folder.hpp"
#include "render/layouts.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;

constexpr int kGridColumns = 6;
constexpr int kGridPanelWidthPx = 320;

struct MainJobOptions {
  std::string scene;       // empty: the built-in default
  std::string out = "out/run";
  std::optional<int> frames;
  std::optional<std::uint64_t> seed;
  std::string checkpoint;  // empty: the shipped model
  infer::RunOptions run;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// DIR may be new, empty, or an earlier simulate/run output (it has scene.yaml), whose frames and
// results are replaced; anything else is refused rather than mixed into.
void prepare_output_folder(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec)) throw UsageError("--out " + out.string() + " exists and is not a folder");
  const bool empty = fs::is_empty(out, ec);
  if (empty) return;
  if (!fs::is_regular_file(out / "scene.yaml", ec)) {
    throw UsageError("--out " + out.string() + " is not empty and not the output of an earlier radar4d run or simulate");
  }
  for (const char* stale : {"frames", "strip.png", "metrics.json"}) fs::remove_all(out / stale, ec);
}

// The one sequence folder inference wrote (the projected input holds one sequence).
fs::path prediction_folder(const fs::path& predictions) {
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(predictions)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  if (folders.size() != 1) throw std::runtime_error("inference wrote " + std::to_string(folders.size()) + " sequences, expected 1");
  return folders.front();
}

// Up to `columns` frames spread evenly over `frames` (first and last included).
std::vector<int> spread(const std::vector<int>& frames, int columns) {
  if (static_cast<int>(frames.size()) <= columns) return frames;
  std::vector<int> picked;
  for (int i = 0; i < columns; ++i) {
    const std::size_t at = static_cast<std::size_t>(i) * (frames.size() - 1) / static_cast<std::size_t>(columns - 1);
    picked.push_back(frames[at]);
  }
  return picked;
}

int run_main_job(MainJobOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path scene = options.scene.empty() ? default_scene_file() : fs::path(options.scene);
  const fs::path checkpoint = options.checkpoint.empty() ? shipped_model_file() : fs::path(options.checkpoint);
  const fs::path out = options.out;
  // The checkpoint is checked before anything is simulated.
  const infer::CheckpointSummary model = infer::network_module().describe_checkpoint(checkpoint);
  if (options.frames && *options.frames < model.frames) {
    throw UsageError("--frames " + std::to_string(*options.frames) + ": " + model.variant + " predicts from " +
                     std::to_string(model.frames) + " frames, so a run needs at least that many");
  }
  prepare_output_folder(out);

  SimulationRequest simulation;
  simulation.scene = scene.string();
  simulation.out = out;
  simulation.frames = options.frames;
  simulation.seed = options.seed;
  simulation.threads = options.run.threads;
  write_simulation(simulation);
  const double simulate_s = seconds_since(start);

  auto stage = std::chrono::steady_clock::now();
  const ScratchFolder projected(out / ".radar4d-projected");
  project_for_checkpoint({out, checkpoint, projected.folder(), std::nullopt, std::nullopt, "radar4d run"});
  const infer::Dataset4dIndex dataset = infer::open_dataset4d(projected.folder());
  const double project_s = seconds_since(stage);

  stage = std::chrono::steady_clock::now();
  const ScratchFolder predictions(out / ".radar4d-predictions");
  infer::InferRequest request;
  request.dataset = projected.folder();
  request.checkpoint = checkpoint;
  request.out = predictions.folder();
  request.run = options.run;
  RunReporter reporter(request.run, "infer", "frames");
  const infer::InferResult inferred = infer::network_module().infer(request);
  reporter.finish();
  const double infer_s = seconds_since(stage);

  // Predictions into the frame folders, scored against the projected ground truth.
  const fs::path sequence_predictions = prediction_folder(predictions.folder());
  const std::string sequence = sequence_predictions.filename().string();
  if (!dataset.frames.count(sequence)) throw std::runtime_error("inference wrote sequence " + sequence + ", not in the projection");
  infer::ConfusionMatrix matrix(2);
  std::vector<int> predicted;
  const std::vector<std::string>& names = dataset.frames.at(sequence);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const fs::path mask_file = sequence_predictions / (names[i] + ".mask.png");
    if (!fs::exists(mask_file)) continue;  // one of the first T − 1 frames
    const int frame = static_cast<int>(i);  // the projection numbers the simulated frames in order
    const fs::path folder = out / "frames" / frame_folder_name(frame);
    const infer::Gray8Pixels mask = infer::read_gray8_png(mask_file, "predicted mask");
    std::vector<std::uint8_t> prediction(mask.samples.size());
    std::transform(mask.samples.begin(), mask.samples.end(), prediction.begin(), [](std::uint8_t v) { return v > 0 ? 1 : 0; });
    matrix.add(infer::read_mask(dataset, sequence, names[i]), prediction);
    fs::rename(mask_file, folder / "mask_pred.png");
    fs::rename(sequence_predictions / (names[i] + ".probs.npy"), folder / "probs.npy");
    predicted.push_back(frame);
  }
  if (predicted.empty()) throw std::runtime_error("no frame got a prediction");

  nlohmann::json metrics = infer::metrics_json(matrix, predicted.size());
  metrics["scene"] = scene.string();
  metrics["checkpoint"] = checkpoint.string();
  metrics["variant"] = model.variant;
  metrics["width"] = model.width;
  metrics["first_predicted_frame"] = predicted.front();
  write_file_atomically(out / "metrics.json", metrics.dump(2) + "\n");

  stage = std::chrono::steady_clock::now();
  std::vector<render::FrameData> shown;
  for (int frame : spread(predicted, kGridColumns)) shown.push_back(render::read_frame(out, frame));
  render::LayoutOptions layout;
  cv::Mat3b strip;
  if (shown.size() == 1) {
    render::PanelRenderer renderer(render::PanelOptions{});
    strip = render::figure1_strip(renderer, shown.front(), layout);
  } else {
    render::PanelOptions panel;
    panel.width_px = kGridPanelWidthPx;
    layout.panel = panel;
    layout.radar_row = true;
    layout.ground_truth_row = true;
    render::PanelRenderer renderer(panel);
    strip = render::grid_strip(renderer, shown, layout);
  }
  render::write_strip_png(out / "strip.png", strip);
  const double render_s = seconds_since(stage);

  const infer::ClassMetrics person = matrix.metrics(1);
  spdlog::info("run: simulate {:.1f} s, project {:.1f} s, infer {:.1f} s ({:.1f} ms per frame in the network), render {:.1f} s",
               simulate_s, project_s, infer_s, inferred.milliseconds_per_frame, render_s);
  std::printf("%s on %s: %zu frames predicted (%d-%d)\n", model.variant.c_str(), scene.filename().string().c_str(),
              predicted.size(), predicted.front(), predicted.back());
  std::printf("person dice %.4f  iou %.4f  precision %.4f  recall %.4f\n", person.dice, person.iou, person.precision,
              person.recall);
  std::printf("wrote %s and %s\n", (out / "strip.png").string().c_str(), (out / "metrics.json").string().c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

Command add_run_command(CLI::App& app) {
  auto options = std::make_shared<MainJobOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "The main job: simulate a scene, predict the person masks, score them and render strip.png");
  cmd->add_option("scene", options->scene, "Scene file (YAML, version 1); default: the built-in " + std::string(kDefaultSceneName));
  cmd->add_option("--out", options->out, "Output folder: frames/, strip.png, metrics.json")->capture_default_str();
  cmd->add_option("--frames", options->frames, "Number of frames (default: the scene's)")->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", options->seed, "Run seed (default: the scene's)");
  cmd->add_option("--checkpoint", options->checkpoint, "Native checkpoint (default: the shipped model, " +
                                                           std::string(kShippedModelName) + ")");
  add_run_options(*cmd, options->run);
  return [options]() { return run_main_job(*options); };
}

}  // namespace radar4d::app
