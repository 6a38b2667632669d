// One scenario end to end, what `radar4d run` does and `radar4d stress` does per sweep point:
// simulate the scene into OUT/frames/<000000>/ (app/simulation_output.hpp), project the frames
// as the checkpoint's training set was (app/recorded_projection.hpp), predict each frame's
// person mask (OUT/frames/<frame>/mask_pred.png and probs.npy), score the predictions against
// the simulated ground truth (OUT/metrics.json, the paper's metrics) and render OUT/strip.png:
// figure1 when one frame has a prediction, else a grid over up to six of them with radar and
// ground-truth rows.
//
// A network taking T frames predicts frames T − 1 … N − 1 (each from itself and its T − 1
// predecessors); the first T − 1 frames have no prediction and are not scored.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "app/simulation_bag.hpp"
#include "core/radar_point.hpp"
#include "infer/metrics/resolution_oracle.hpp"
#include "infer/metrics/segmentation_metrics.hpp"
#include "infer/model/network_module.hpp"

namespace radar4d::app {

struct ScenarioRequest {
  std::filesystem::path scene;           // the scene file (named in messages when scene_text is given)
  std::string scene_text;                // when not empty, the scene itself, read as if it were a
  std::filesystem::path scene_base_dir;  // file in this folder
  std::filesystem::path out;             // new, empty, or an earlier run's output (replaced)
  std::optional<int> frames;             // default: the scene's
  std::optional<std::uint64_t> seed;     // default: the scene's
  std::filesystem::path checkpoint;
  infer::RunOptions run;
  std::optional<SimulationBagOptions> rosbag;  // also record the simulated run as a ROS 1 bag
};

struct ScenarioResult {
  infer::CheckpointSummary model;
  infer::ClassMetrics person;                   // argmax, the paper's rule
  std::optional<double> person_threshold;       // the checkpoint's
  std::optional<infer::ClassMetrics> decision;  // with it: of the masks written (mask_pred.png)
  std::vector<int> predicted_frames;
  nlohmann::json metrics;  // what OUT/metrics.json holds
  double simulate_s = 0, project_s = 0, infer_s = 0, render_s = 0;
  double network_ms_per_frame = 0;
};

// The checkpoint's summary; UsageError when `frames` is set and below the network's T.
infer::CheckpointSummary check_scenario_checkpoint(const std::filesystem::path& checkpoint, std::optional<int> frames);

// OUT may be new, empty, or an earlier simulate/run output (it has scene.yaml), whose frames and
// results are replaced; anything else is refused (UsageError) rather than mixed into.
void prepare_run_folder(const std::filesystem::path& out);

// The radar points labelled person in a frame, and metrics.json's "person_points_per_frame" over
// the scored frames: {"median", "min", "max"} (the lower middle for an even count). Beside the
// metrics they tell a model that misses a person from a radar that returns one point of it.
int person_point_count(const std::vector<RadarPoint>& points);
nlohmann::json person_points_json(std::vector<int> counts);

// The scoring of a run's predicted frames (run and live alike): the argmax masks' confusion
// matrix (metrics.json's "person", the paper's rule), with a person threshold the decision
// masks' (what mask_pred.png holds: metrics.json's "decision"), the resolution oracle and the
// person points per frame.
class RunScore {
 public:
  explicit RunScore(std::optional<double> person_threshold) : person_threshold_(person_threshold) {}
  void add(std::span<const std::uint8_t> truth, std::span<const std::uint8_t> argmax_mask,
           std::span<const std::uint8_t> decision_mask, int person_points);
  // metrics.json's scores: {"person", "background", "frames", ["decision": {"person_threshold",
  // "person", "background"}], "resolution_oracle", "person_points_per_frame"}.
  nlohmann::json metrics_json() const;
  infer::ClassMetrics person() const { return argmax_.metrics(1); }
  std::optional<infer::ClassMetrics> decision() const;
  std::size_t frames() const { return person_points_.size(); }

 private:
  std::optional<double> person_threshold_;
  infer::ConfusionMatrix argmax_{2};
  infer::ConfusionMatrix decided_{2};
  infer::ResolutionOracle oracle_;
  std::vector<int> person_points_;
};

// The checkpoint's person threshold (its metadata's "decision"), as describe_checkpoint gave it.
std::optional<double> person_threshold_of(const infer::CheckpointSummary& model);

// InputError / UsageError for a bad scene, checkpoint or output folder, before anything is written.
ScenarioResult run_scenario(const ScenarioRequest& request);

}  // namespace radar4d::app
