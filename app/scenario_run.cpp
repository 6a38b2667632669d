#include "app/scenario_run.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "app/progress.hpp"
#include "app/recorded_projection.hpp"
#include "app/run_options.hpp"
#include "app/simulation_output.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "core/frame_naming.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/dataset/npy.hpp"
#include "infer/io/png_codec.hpp"
#include "infer/io/radar_pcd.hpp"
#include "infer/metrics/decision_threshold.hpp"
#include "infer/metrics/resolution_oracle.hpp"
#include "render/frame_folder.hpp"
#include "render/layouts.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;

constexpr int kGridColumns = 6;
constexpr int kGridPanelWidthPx = 320;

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

}  // namespace

// DIR may be new, empty, or an earlier simulate/run output (it has scene.yaml), whose frames and
// results are replaced; anything else is refused rather than mixed into.
void prepare_run_folder(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec)) throw UsageError("--out " + out.string() + " exists and is not a folder");
  const bool empty = fs::is_empty(out, ec);
  if (empty) return;
  if (!fs::is_regular_file(out / "scene.yaml", ec)) {
    throw UsageError("--out " + out.string() + " is not empty and not the output of an earlier radar4d run or simulate");
  }
  for (const char* stale : {"frames", "strip.png", "metrics.json", "live.json", "masks"}) fs::remove_all(out / stale, ec);
}

int person_point_count(const std::vector<RadarPoint>& points) {
  return static_cast<int>(std::count_if(points.begin(), points.end(), [](const RadarPoint& p) {
    return p.label == static_cast<std::uint16_t>(PointLabel::kPerson);
  }));
}

nlohmann::json person_points_json(std::vector<int> counts) {
  if (counts.empty()) return {{"median", 0}, {"min", 0}, {"max", 0}};
  std::sort(counts.begin(), counts.end());
  return {{"median", counts[(counts.size() - 1) / 2]}, {"min", counts.front()}, {"max", counts.back()}};
}

void RunScore::add(std::span<const std::uint8_t> truth, std::span<const std::uint8_t> argmax_mask,
                   std::span<const std::uint8_t> decision_mask, int person_points) {
  argmax_.add(truth, argmax_mask);
  if (person_threshold_) decided_.add(truth, decision_mask);
  oracle_.add(truth);
  person_points_.push_back(person_points);
}

std::optional<infer::ClassMetrics> RunScore::decision() const {
  if (!person_threshold_) return std::nullopt;
  return decided_.metrics(1);
}

nlohmann::json RunScore::metrics_json() const {
  nlohmann::json metrics = infer::metrics_json(argmax_, frames());
  if (person_threshold_) {
    nlohmann::json decision = infer::metrics_json(decided_, frames());
    decision.erase("frames");
    decision["person_threshold"] = *person_threshold_;
    metrics["decision"] = decision;
  }
  metrics["resolution_oracle"] = infer::to_json(oracle_.best());
  metrics["person_points_per_frame"] = person_points_json(person_points_);
  return metrics;
}

std::optional<double> person_threshold_of(const infer::CheckpointSummary& model) {
  return infer::person_threshold_of(model.meta, "checkpoint");
}

infer::CheckpointSummary check_scenario_checkpoint(const fs::path& checkpoint, std::optional<int> frames) {
  infer::CheckpointSummary model = infer::network_module().describe_checkpoint(checkpoint);
  if (frames && *frames < model.frames) {
    throw UsageError("--frames " + std::to_string(*frames) + ": " + model.variant + " predicts from " +
                     std::to_string(model.frames) + " frames, so a run needs at least that many");
  }
  return model;
}

ScenarioResult run_scenario(const ScenarioRequest& request) {
  ScenarioResult result;
  const auto start = std::chrono::steady_clock::now();
  const fs::path& out = request.out;
  const fs::path& checkpoint = request.checkpoint;
  result.model = check_scenario_checkpoint(checkpoint, request.frames);
  prepare_run_folder(out);

  SimulationRequest simulation;
  simulation.scene = request.scene.string();
  simulation.scene_text = request.scene_text;
  simulation.scene_base_dir = request.scene_base_dir;
  simulation.out = out;
  simulation.frames = request.frames;
  simulation.seed = request.seed;
  simulation.threads = request.run.threads;
  simulation.rosbag = request.rosbag;
  write_simulation(simulation);
  result.simulate_s = seconds_since(start);

  auto stage = std::chrono::steady_clock::now();
  const ScratchFolder projected(out / ".radar4d-projected");
  project_for_checkpoint({out, checkpoint, result.model.meta, projected.folder(), std::nullopt, std::nullopt, "radar4d run"});
  const infer::Dataset4dIndex dataset = infer::open_dataset4d(projected.folder());
  result.project_s = seconds_since(stage);

  stage = std::chrono::steady_clock::now();
  const ScratchFolder predictions(out / ".radar4d-predictions");
  infer::InferRequest infer_request;
  infer_request.dataset = projected.folder();
  infer_request.checkpoint = checkpoint;
  infer_request.out = predictions.folder();
  infer_request.run = request.run;
  RunReporter reporter(infer_request.run, "infer", "frames");
  const infer::InferResult inferred = infer::network_module().infer(infer_request);
  reporter.finish();
  result.infer_s = seconds_since(stage);
  result.network_ms_per_frame = inferred.milliseconds_per_frame;

  // Predictions into the frame folders, scored against the projected ground truth.
  const fs::path sequence_predictions = prediction_folder(predictions.folder());
  const std::string sequence = sequence_predictions.filename().string();
  if (!dataset.frames.count(sequence)) throw std::runtime_error("inference wrote sequence " + sequence + ", not in the projection");
  result.person_threshold = person_threshold_of(result.model);
  RunScore score(result.person_threshold);
  std::vector<int>& predicted = result.predicted_frames;
  const std::vector<std::string>& names = dataset.frames.at(sequence);
  const std::size_t pixels = static_cast<std::size_t>(infer::kMaskSize) * infer::kMaskSize;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const fs::path mask_file = sequence_predictions / (names[i] + ".mask.png");
    if (!fs::exists(mask_file)) continue;  // one of the first T − 1 frames
    const int frame = static_cast<int>(i);  // the projection numbers the simulated frames in order
    const fs::path folder = out / "frames" / frame_folder_name(frame);
    const infer::Gray8Pixels mask = infer::read_gray8_png(mask_file, "predicted mask");
    std::vector<std::uint8_t> decided(mask.samples.size());
    std::transform(mask.samples.begin(), mask.samples.end(), decided.begin(), [](std::uint8_t v) { return v > 0 ? 1 : 0; });
    // The argmax masks from the probabilities infer wrote, by its rule (person > background).
    const fs::path probabilities_file = sequence_predictions / (names[i] + ".probs.npy");
    const std::vector<float> probabilities = infer::read_npy_f4(probabilities_file).values;
    if (probabilities.size() != 2 * pixels) throw std::runtime_error(probabilities_file.string() + ": not 2 x 128 x 128 probabilities");
    std::vector<std::uint8_t> argmax(pixels);
    for (std::size_t p = 0; p < pixels; ++p) argmax[p] = probabilities[pixels + p] > probabilities[p] ? 1 : 0;
    const std::vector<std::uint8_t> truth = infer::read_mask(dataset, sequence, names[i]);
    score.add(truth, argmax, decided, person_point_count(infer::read_radar_pcd(folder / "radar.pcd")));
    fs::rename(mask_file, folder / "mask_pred.png");
    fs::rename(probabilities_file, folder / "probs.npy");
    predicted.push_back(frame);
  }
  if (predicted.empty()) throw std::runtime_error("no frame got a prediction");

  result.person = score.person();
  result.decision = score.decision();
  nlohmann::json& metrics = result.metrics;
  metrics = score.metrics_json();
  metrics["scene"] = request.scene.string();
  metrics["checkpoint"] = checkpoint.string();
  metrics["variant"] = result.model.variant;
  metrics["width"] = result.model.width;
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
  result.render_s = seconds_since(stage);
  return result;
}

}  // namespace radar4d::app
