// radar4d simulate SCENE --out DIR: per frame radar.pcd, labels.png (person ids in the thermal
// camera frame) and frame.json, and DIR/scene.yaml.
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include "app/commands.hpp"
#include "app/frame_json.hpp"
#include "app/progress.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "infer/io/label_png.hpp"
#include "infer/io/radar_pcd.hpp"
#include "sim/scene/scene_loader.hpp"
#include "sim/simulator.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;

struct SimulateOptions {
  std::string scene;
  std::string out = "out/simulate";
  std::optional<int> frames;
  std::optional<std::uint64_t> seed;
  int threads = 0;
  bool ascii = false;
};

std::string frame_folder(int frame) {
  char name[16];
  std::snprintf(name, sizeof name, "%06d", frame);
  return name;
}

int run_simulate(const SimulateOptions& options) {
  const int threads = options.threads > 0 ? options.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));

  // Everything the run needs is read and checked before anything is written.
  const sim::Scene scene = sim::load_scene(options.scene);
  const int frames = options.frames.value_or(scene.frames);
  sim::SimulatorOptions sim_options;
  sim_options.caster.threads = threads;
  sim_options.seed = options.seed;
  sim::Simulator simulator(scene, sim_options);
  spdlog::info("scene '{}': {} static triangles, {} people, {} frames at {} Hz, seed {}, {} threads", scene.name,
               simulator.world().static_triangle_count(), scene.people.size(), frames, scene.frame_rate_hz,
               simulator.seed(), threads);

  const fs::path out(options.out);
  std::error_code ec;
  fs::create_directories(out / "frames", ec);
  if (ec) throw UsageError("cannot create output folder " + out.string() + ": " + ec.message());
  sim::Scene resolved = scene;
  resolved.seed = simulator.seed();
  resolved.frames = frames;
  write_file_atomically(out / "scene.yaml", sim::resolved_scene_yaml(resolved));

  Progress progress("simulate", static_cast<size_t>(frames), "frames");
  size_t total_points = 0;
  for (int frame = 0; frame < frames; ++frame) {
    const sim::SimulatedFrame result = simulator.simulate(frame);
    const fs::path folder = out / "frames" / frame_folder(frame);
    fs::create_directories(folder);
    infer::write_radar_pcd(folder / "radar.pcd", result.radar.points,
                           options.ascii ? infer::PcdEncoding::kAscii : infer::PcdEncoding::kBinary);
    infer::write_label_png(folder / "labels.png", simulator.thermal_labels(result));
    write_file_atomically(folder / "frame.json", frame_json(simulator, result).dump(2) + "\n");
    total_points += result.radar.points.size();
    progress.advance(static_cast<size_t>(frame) + 1);
  }
  progress.finish();
  spdlog::info("wrote {} frames ({} points) to {}", frames, total_points, out.string());
  return 0;
}

}  // namespace

Command add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate raw sensor outputs per frame (radar.pcd, labels.png, frame.json)");
  cmd->add_option("scene", options->scene, "Scene file (YAML, version 1)")->required();
  cmd->add_option("--out", options->out, "Output folder")->capture_default_str();
  cmd->add_option("--frames", options->frames, "Number of frames (default: the scene's)")->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", options->seed, "Run seed (default: the scene's)");
  cmd->add_option("--threads", options->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  cmd->add_flag("--ascii", options->ascii, "Write ASCII PCD instead of binary");
  return [options]() { return run_simulate(*options); };
}

}  // namespace radar4d::app
