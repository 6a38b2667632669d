// `radar4d run --live` (and `stress --live`): the scenario of app/scenario_run.hpp processed as a
// live system would, frame by frame in memory, paced at the scene's frame rate. Perception is
// two stages, each on its own thread, in frame order, joined by a queue of two frames:
//   1. simulation: wait until the frame is due (start + frame / rate), then simulate the radar
//      and the ground-truth labels of the mask's pixels;
//   2. projection and inference: the points into the thermal image and the five views with the
//      checkpoint's point statistics and realization, then the network (one LibTorch thread) on
//      the frame and its T − 1 predecessors (FramePredictor), the mask scored and written.
// Perception drops no frame: when it falls behind, later frames start late, which the achieved
// rate and the perception latency (due time to mask) show. A third thread, the viewer, lowered
// in priority, shows the newest perceived frame whenever it is free, as a display would: it
// simulates the camera and thermal images of that frame (in a real rig the cameras deliver them;
// here they are part of the picture only; the radar points are perception's, not cast again)
// and renders the figure1 strip (camera, thermal, radar, prediction); frames that arrive while it is busy are skipped, except the last, which is
// always shown. Writes OUT/live.json (rates and per-stage latency), OUT/metrics.json (as run),
// OUT/strip.png (the last frame's figure1) and OUT/masks/<frame>.png (person 255).
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "app/scenario_run.hpp"

namespace radar4d::app {

struct LiveRequest {
  ScenarioRequest scenario;
  std::optional<double> rate_hz;  // default: the scene's frame rate; 0: as fast as the stages go
};

// Milliseconds per frame of one stage (or end to end), over every frame.
struct StageLatency {
  std::string stage;
  double mean_ms = 0, p50_ms = 0, p95_ms = 0, max_ms = 0;
};

struct LiveResult {
  infer::CheckpointSummary model;
  infer::ClassMetrics person;                   // argmax, the paper's rule
  std::optional<double> person_threshold;       // the checkpoint's
  std::optional<infer::ClassMetrics> decision;  // with it: of the masks written
  std::vector<int> predicted_frames;
  nlohmann::json metrics;  // OUT/metrics.json
  nlohmann::json live;     // OUT/live.json
  int frames = 0;
  double target_hz = 0;    // 0: unpaced
  double achieved_hz = 0;  // frames / (time from the first frame's start to the last one rendered)
  int late_frames = 0;     // perceived more than one frame period after they were due
  int shown_frames = 0;    // strips the viewer rendered
  double shown_hz = 0;     // shown_frames over the run's wall time
  // simulation, projection, inference, perception (due to mask), images (the viewer's camera and
  // thermal images), rendering (the strip), display (due to strip)
  std::vector<StageLatency> stages;
  const StageLatency& stage(const std::string& name) const;
};

// InputError / UsageError as run_scenario's, and InputError for a checkpoint that records no
// point statistics (a live run cannot measure them first).
LiveResult run_live_scenario(const LiveRequest& request);

// The table run --live prints: one row per stage, mean, p50, p95 and max in ms.
std::string latency_table(const LiveResult& result);

// Linear interpolation between order statistics (NumPy's default percentile); 0 for no values.
double percentile(std::vector<double> values, double q);

}  // namespace radar4d::app
