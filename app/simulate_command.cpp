// radar4d simulate SCENE --out DIR: per frame radar.pcd, camera.png, thermal.png, labels.png
// (person ids in the thermal camera frame) and frame.json, and DIR/scene.yaml
// (app/simulation_output.hpp); with --rosbag FILE also the run as a ROS 1 bag
// (app/simulation_bag.hpp).
#include <memory>
#include <optional>
#include <string>

#include "app/commands.hpp"
#include "app/simulation_output.hpp"

namespace radar4d::app {
namespace {

struct SimulateOptions {
  std::string scene;
  std::string out = "out/simulate";
  std::optional<int> frames;
  std::optional<std::uint64_t> seed;
  int threads = 0;
  bool ascii = false;
  RosbagCommandLine rosbag;
};

int run_simulate(const SimulateOptions& options) {
  SimulationRequest request;
  request.scene = options.scene;
  request.out = options.out;
  request.frames = options.frames;
  request.seed = options.seed;
  request.threads = options.threads;
  request.ascii = options.ascii;
  request.rosbag = rosbag_options_from(options.rosbag);
  return write_simulation(request);
}

}  // namespace

Command add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate raw sensor outputs per frame (radar.pcd, camera.png, thermal.png, labels.png, frame.json)");
  cmd->add_option("scene", options->scene, "Scene file (YAML, version 1)")->required();
  cmd->add_option("--out", options->out, "Output folder")->capture_default_str();
  cmd->add_option("--frames", options->frames, "Number of frames (default: the scene's)")->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", options->seed, "Run seed (default: the scene's)");
  cmd->add_option("--threads", options->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_flag("--ascii", options->ascii, "Write ASCII PCD instead of binary");
  add_rosbag_options(*cmd, options->rosbag);
  return [options]() { return run_simulate(*options); };
}

}  // namespace radar4d::app
