// radar4d run [SCENE] [--out DIR] [--frames N] [--checkpoint CKPT]: the main job, one scenario
// end to end (app/scenario_run.hpp) with the built-in scene and the shipped model by default
// (app/data_paths.hpp); prints the person metrics.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "app/data_paths.hpp"
#include "app/live_run.hpp"
#include "app/run_options.hpp"
#include "app/scenario_run.hpp"
#include "core/error.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;

struct MainJobOptions {
  std::string scene;       // empty: the built-in default
  std::string out = "out/run";
  std::optional<int> frames;
  std::optional<std::uint64_t> seed;
  std::string checkpoint;  // empty: the shipped model
  bool live = false;
  std::optional<double> live_rate_hz;
  infer::RunOptions run;
  RosbagCommandLine rosbag;
};

// The person metrics: the paper's (argmax), those of the masks written when the checkpoint has a
// person threshold, then metrics.json's resolution_oracle, the yardstick they read against.
void print_person_metrics(const infer::ClassMetrics& person, std::optional<double> person_threshold,
                          const std::optional<infer::ClassMetrics>& decision, const nlohmann::json& metrics) {
  std::printf("person dice %.4f  iou %.4f  precision %.4f  recall %.4f  (argmax, the paper's rule)\n", person.dice,
              person.iou, person.precision, person.recall);
  if (person_threshold && decision) {
    std::printf("person dice %.4f  iou %.4f  precision %.4f  recall %.4f  (the model's threshold %.2f: the masks written)\n",
                decision->dice, decision->iou, decision->precision, decision->recall, *person_threshold);
  }
  const nlohmann::json& oracle = metrics.at("resolution_oracle").at("person");
  std::printf("resolution oracle dice %.4f  iou %.4f  (what the EA view's 28 x 44 cells allow a perfect detector)\n",
              oracle.at("dice").get<double>(), oracle.at("iou").get<double>());
}

int run_live(const ScenarioRequest& request, std::optional<double> rate_hz) {
  const LiveResult result = run_live_scenario({request, rate_hz});
  char pace[64] = "unpaced";
  if (result.target_hz > 0) std::snprintf(pace, sizeof pace, "paced at %g Hz", result.target_hz);
  std::printf("%s on %s, live: %d frames, %.2f Hz achieved (%s), %d late\n", result.model.variant.c_str(),
              request.scene.filename().string().c_str(), result.frames, result.achieved_hz, pace, result.late_frames);
  std::printf("%s", latency_table(result).c_str());
  std::printf("viewer: %d of %d frames shown, %.2f Hz\n", result.shown_frames, result.frames, result.shown_hz);
  print_person_metrics(result.person, result.person_threshold, result.decision, result.metrics);
  std::printf("wrote %s, %s and %s\n", (request.out / "strip.png").string().c_str(),
              (request.out / "metrics.json").string().c_str(), (request.out / "live.json").string().c_str());
  std::fflush(stdout);
  return 0;
}

int run_main_job(const MainJobOptions& options) {
  ScenarioRequest request;
  request.scene = options.scene.empty() ? default_scene_file() : fs::path(options.scene);
  request.checkpoint = options.checkpoint.empty() ? shipped_model_file() : fs::path(options.checkpoint);
  request.out = options.out;
  request.frames = options.frames;
  request.seed = options.seed;
  request.run = options.run;
  request.rosbag = rosbag_options_from(options.rosbag);
  if (options.live && request.rosbag) throw UsageError("--rosbag records the simulated frames of a run, not of --live");
  if (options.live) return run_live(request, options.live_rate_hz);
  if (options.live_rate_hz) throw UsageError("--live-rate needs --live");
  const ScenarioResult result = run_scenario(request);

  spdlog::info("run: simulate {:.1f} s, project {:.1f} s, infer {:.1f} s ({:.1f} ms per frame in the network), render {:.1f} s",
               result.simulate_s, result.project_s, result.infer_s, result.network_ms_per_frame, result.render_s);
  std::printf("%s on %s: %zu frames predicted (%d-%d)\n", result.model.variant.c_str(),
              request.scene.filename().string().c_str(), result.predicted_frames.size(), result.predicted_frames.front(),
              result.predicted_frames.back());
  print_person_metrics(result.person, result.person_threshold, result.decision, result.metrics);
  std::printf("wrote %s and %s\n", (request.out / "strip.png").string().c_str(), (request.out / "metrics.json").string().c_str());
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
  cmd->add_flag("--live", options->live,
                 "Process the frames as a live system, in memory at the scene's frame rate; report the achieved rate "
                 "and each stage's latency (live.json)");
  cmd->add_option("--live-rate", options->live_rate_hz, "With --live: the pace in Hz (default: the scene's frame rate; 0: unpaced)");
  add_run_options(*cmd, options->run);
  add_rosbag_options(*cmd, options->rosbag);
  return [options]() { return run_main_job(*options); };
}

}  // namespace radar4d::app
