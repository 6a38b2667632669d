#include "app/simulation_output.hpp"

#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <system_error>
#include <thread>

#include "app/frame_json.hpp"
#include "app/progress.hpp"
#include "core/frame_naming.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "infer/io/calibration_file.hpp"
#include "infer/io/image_png.hpp"
#include "infer/io/label_png.hpp"
#include "infer/io/radar_pcd.hpp"
#include "sim/scene/scene_loader.hpp"
#include "sim/simulator.hpp"

namespace radar4d::app {

namespace fs = std::filesystem;

int write_simulation(const SimulationRequest& request) {
  const int threads =
      request.threads > 0 ? request.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control parallelism(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));

  // Everything the run needs is read and checked before anything is written.
  const sim::Scene scene = request.scene_text.empty()
                               ? sim::load_scene(request.scene)
                               : sim::load_scene_from_text(request.scene_text, request.scene, request.scene_base_dir);
  const int frames = request.frames.value_or(scene.frames);
  sim::SimulatorOptions sim_options;
  sim_options.caster.threads = threads;
  sim_options.caster.isa = request.embree_isa;
  sim_options.seed = request.seed;
  sim::Simulator simulator(scene, sim_options);
  spdlog::info("scene '{}': {} static triangles, {} people, {} frames at {} Hz, seed {}, {} threads", scene.name,
               simulator.world().static_triangle_count(), scene.people.size(), frames, scene.frame_rate_hz,
               simulator.seed(), threads);

  // The bag's temporary is opened before anything else is written, so a path that cannot be
  // written stops the run with nothing left behind; it gets its final name when every frame is in.
  std::error_code ec;
  std::optional<SimulationBag> bag;
  if (request.rosbag) {
    const fs::path parent = request.rosbag->file.parent_path();
    if (!parent.empty()) fs::create_directories(parent, ec);
    bag.emplace(*request.rosbag, simulator.calibration());
  }

  const fs::path& out = request.out;
  fs::create_directories(out / "frames", ec);
  if (ec) throw UsageError("cannot create output folder " + out.string() + ": " + ec.message());
  sim::Scene resolved = scene;
  resolved.seed = simulator.seed();
  resolved.frames = frames;
  write_file_atomically(out / "scene.yaml", sim::resolved_scene_yaml(resolved));
  // What `radar4d project` needs to reproject radar.pcd into the thermal image.
  infer::write_calibration_file(out / "calibration.yaml",
                                infer::ThermalCalibration{simulator.calibration().thermal.intrinsics,
                                                          simulator.calibration().thermal_from_radar()});

  std::unique_ptr<Progress> progress;
  if (request.progress) progress = std::make_unique<Progress>("simulate", static_cast<size_t>(frames), "frames");
  size_t total_points = 0;
  double radar_s = 0, images_s = 0, labels_s = 0;
  for (int frame = 0; frame < frames; ++frame) {
    auto start = std::chrono::steady_clock::now();
    const sim::SimulatedFrame result = simulator.simulate(frame);
    radar_s += seconds_since(start);
    const fs::path folder = out / "frames" / frame_folder_name(frame);
    fs::create_directories(folder);
    infer::write_radar_pcd(folder / "radar.pcd", result.radar.points,
                           request.ascii ? infer::PcdEncoding::kAscii : infer::PcdEncoding::kBinary);
    start = std::chrono::steady_clock::now();
    const Rgb8Image camera = simulator.camera_image(result);
    const TemperatureImage thermal = simulator.thermal_image(result);
    images_s += seconds_since(start);
    infer::write_rgb8_png(folder / "camera.png", camera);
    infer::write_temperature_png(folder / "thermal.png", thermal);
    start = std::chrono::steady_clock::now();
    const LabelImage labels = simulator.thermal_labels(result);
    labels_s += seconds_since(start);
    infer::write_label_png(folder / "labels.png", labels);
    write_file_atomically(folder / "frame.json", frame_json(simulator, result).dump(2) + "\n");
    if (bag) {
      bag->add_frame(result.radar.time_s, result.ego, result.radar.points, thermal,
                     request.rosbag->topics.labels.empty() ? nullptr : &labels, camera);
    }
    total_points += result.radar.points.size();
    if (progress) progress->advance(static_cast<size_t>(frame) + 1);
  }
  if (progress) progress->finish();
  if (bag) {
    bag->finish();
    spdlog::info("recorded the run as ROS 1 bag {} (stamps from {})", request.rosbag->file.string(),
                 rosbag_io::stamp_text(request.rosbag->start_ns));
  }
  const double per_frame_ms = 1000.0 / std::max(frames, 1);
  spdlog::info("wrote {} frames ({} points) to {}; per frame: radar {:.1f} ms, camera and thermal images {:.1f} ms, "
               "labels {:.1f} ms",
               frames, total_points, out.string(), radar_s * per_frame_ms, images_s * per_frame_ms,
               labels_s * per_frame_ms);
  return 0;
}

}  // namespace radar4d::app
