#include "app/live_run.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include <sys/resource.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include "app/frame_json.hpp"
#include "app/recorded_projection.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/frame_naming.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/heatmap/heatmaps.hpp"
#include "infer/io/png_codec.hpp"
#include "infer/metrics/resolution_oracle.hpp"
#include "render/frame_folder.hpp"
#include "render/layouts.hpp"
#include "render/panels.hpp"
#include "sim/scene/scene_loader.hpp"
#include "sim/simulator.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double milliseconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

// A bounded FIFO between two stages. close() ends it: push() then refuses, and pop() returns
// std::nullopt once the queue is drained.
template <typename T>
class StageQueue {
 public:
  explicit StageQueue(std::size_t capacity) : capacity_(capacity) {}

  bool push(T item) {
    std::unique_lock lock(mutex_);
    not_full_.wait(lock, [&] { return closed_ || items_.size() < capacity_; });
    if (closed_) return false;
    items_.push_back(std::move(item));
    not_empty_.notify_one();
    return true;
  }
  std::optional<T> pop() {
    std::unique_lock lock(mutex_);
    not_empty_.wait(lock, [&] { return closed_ || !items_.empty(); });
    if (items_.empty()) return std::nullopt;
    T item = std::move(items_.front());
    items_.pop_front();
    not_full_.notify_one();
    return item;
  }
  void close() {
    std::lock_guard lock(mutex_);
    closed_ = true;
    not_full_.notify_all();
    not_empty_.notify_all();
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable not_full_, not_empty_;
  std::deque<T> items_;
  bool closed_ = false;
};

// One frame on its way through perception.
struct LiveFrame {
  int index = 0;
  Clock::time_point due;
  std::vector<RadarPoint> points;
  std::vector<std::uint8_t> truth_mask;  // 128 × 128, 1 = person
  std::optional<infer::FramePrediction> predicted;
  double simulation_ms = 0, projection_ms = 0, inference_ms = 0;
};
using FramePtr = std::unique_ptr<LiveFrame>;

// A perceived frame for the viewer to show.
struct ViewerJob {
  int index = 0;
  Clock::time_point due;
  std::vector<RadarPoint> points;  // what perception simulated: the viewer draws them, not casts them again
  std::optional<std::vector<std::uint8_t>> predicted;
};

// The newest perceived frame, which the viewer takes when it is free: a frame replaced before
// the viewer took it is skipped, as a display skips frames it is too slow for.
class LatestFrame {
 public:
  void publish(ViewerJob job) {
    std::lock_guard lock(mutex_);
    if (job_) ++skipped_;
    job_ = std::move(job);
    changed_.notify_one();
  }
  void finish() {
    std::lock_guard lock(mutex_);
    finished_ = true;
    changed_.notify_all();
  }
  // The newest job, or std::nullopt once perception has finished and every job was taken.
  std::optional<ViewerJob> take() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return finished_ || job_; });
    std::optional<ViewerJob> out = std::move(job_);
    job_.reset();
    return out;
  }
  int skipped() {
    std::lock_guard lock(mutex_);
    return skipped_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<ViewerJob> job_;
  bool finished_ = false;
  int skipped_ = 0;
};

// The first exception of any stage; once set, every stage stops.
class PipelineFailure {
 public:
  void set(std::exception_ptr error) {
    std::lock_guard lock(mutex_);
    if (!error_) error_ = std::move(error);
  }
  void rethrow_if_set() {
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::mutex mutex_;
  std::exception_ptr error_;
};

StageLatency latency_of(const std::string& stage, const std::vector<double>& ms) {
  StageLatency out;
  out.stage = stage;
  if (ms.empty()) return out;
  double sum = 0;
  for (double v : ms) sum += v;
  out.mean_ms = sum / static_cast<double>(ms.size());
  out.p50_ms = percentile(ms, 50);
  out.p95_ms = percentile(ms, 95);
  out.max_ms = *std::max_element(ms.begin(), ms.end());
  return out;
}

nlohmann::json to_json(const StageLatency& s) {
  return {{"mean_ms", s.mean_ms}, {"p50_ms", s.p50_ms}, {"p95_ms", s.p95_ms}, {"max_ms", s.max_ms}};
}

}  // namespace

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double at = std::clamp(q, 0.0, 100.0) / 100.0 * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (at - static_cast<double>(below)) * (values[above] - values[below]);
}

LiveResult run_live_scenario(const LiveRequest& live) {
  const ScenarioRequest& request = live.scenario;
  LiveResult result;

  // Everything is read and checked before anything is written or the clock starts.
  const sim::Scene scene = request.scene_text.empty()
                               ? sim::load_scene(request.scene.string())
                               : sim::load_scene_from_text(request.scene_text, request.scene.string(), request.scene_base_dir);
  const int frames = request.frames.value_or(scene.frames);
  const double rate_hz = live.rate_hz.value_or(scene.frame_rate_hz);
  if (!std::isfinite(rate_hz) || rate_hz < 0) throw UsageError("--live-rate: expected a rate in Hz ≥ 0 (0: unpaced)");
  result.model = check_scenario_checkpoint(request.checkpoint, frames);
  const CheckpointProjection projection = checkpoint_projection(result.model.meta, request.checkpoint.string(), "");
  if (!projection.stats) {
    throw InputError(request.checkpoint.string(), 0,
                     "records no point statistics (pcd_stats): a live run projects each frame as it comes and cannot "
                     "measure them first; run without --live");
  }
  // Perception simulates the radar and the ground truth; the viewer has its own simulator, whose
  // world it poses for the frame it shows (its people and ego pose, for the images and the boxes)
  // and draws perception's points of that frame.
  sim::SimulatorOptions sim_options;
  sim_options.seed = request.seed;
  sim::Simulator simulator(scene, sim_options);
  sim::Simulator viewer_simulator(scene, sim_options);
  infer::RunOptions network_run = request.run;
  network_run.threads = 1;
  const std::unique_ptr<infer::FramePredictor> predictor =
      infer::network_module().open_predictor(request.checkpoint, network_run);

  const fs::path& out = request.out;
  prepare_run_folder(out);
  std::error_code ec;
  fs::create_directories(out / "masks", ec);
  if (ec) throw UsageError("cannot create output folder " + out.string() + ": " + ec.message());
  sim::Scene resolved = scene;
  resolved.seed = simulator.seed();
  resolved.frames = frames;
  write_file_atomically(out / "scene.yaml", sim::resolved_scene_yaml(resolved));

  const PinholeIntrinsics thermal_intrinsics = simulator.calibration().thermal.intrinsics;
  const Eigen::Isometry3d thermal_from_radar = simulator.calibration().thermal_from_radar();
  const std::vector<std::uint32_t> mask_pixels =
      infer::mask_source_pixels(thermal_intrinsics.width_px, thermal_intrinsics.height_px);
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(rate_hz > 0 ? 1.0 / rate_hz : 0.0));

  StageQueue<FramePtr> simulated(2);
  LatestFrame latest;
  PipelineFailure failure;
  const auto fail = [&](std::exception_ptr error) {
    failure.set(std::move(error));
    simulated.close();
    latest.finish();
  };
  std::vector<double> simulation_ms, projection_ms, inference_ms, perception_ms;
  std::vector<double> images_ms, rendering_ms, display_ms;
  std::vector<Clock::time_point> perceived_at;
  RunScore score(predictor->person_threshold());
  cv::Mat3b last_strip;
  int last_shown = -1;
  const Clock::time_point start = Clock::now();

  // Each stage computes on its own thread only (a one-thread arena for the ray casting and the
  // images, one LibTorch thread), so on two cores perception keeps its pace and the viewer,
  // lowered in priority, takes what is left.
  std::thread simulation_stage([&] {
    try {
      tbb::task_arena one_thread(1);
      for (int f = 0; f < frames; ++f) {
        auto frame = std::make_unique<LiveFrame>();
        frame->index = f;
        frame->due = start + f * period;
        std::this_thread::sleep_until(frame->due);
        const Clock::time_point began = Clock::now();
        one_thread.execute([&] {
          const sim::SimulatedFrame simulated_frame = simulator.simulate(f);
          frame->points = simulated_frame.radar.points;
          // The ground-truth mask needs only the labels of the pixels it samples.
          frame->truth_mask = infer::person_mask_from_labels(simulator.thermal_labels(simulated_frame, mask_pixels));
        });
        frame->simulation_ms = milliseconds(began, Clock::now());
        if (!simulated.push(std::move(frame))) return;
      }
      simulated.close();
    } catch (...) {
      fail(std::current_exception());
    }
  });

  std::thread inference_stage([&] {
    try {
      infer::HeatmapSet views;
      while (std::optional<FramePtr> next = simulated.pop()) {
        LiveFrame& frame = **next;
        Clock::time_point began = Clock::now();
        const std::vector<infer::ProjectedPoint> in_image =
            infer::project_to_image(frame.points, thermal_from_radar, thermal_intrinsics);
        infer::project_heatmaps_into(in_image, *projection.stats, projection.realization, views,
                                     infer::ImageSize{thermal_intrinsics.width_px, thermal_intrinsics.height_px},
                                     infer::HeatmapThreads::kOne);
        Clock::time_point done = Clock::now();
        frame.projection_ms = milliseconds(began, done);
        began = done;
        predictor->push(views);
        if (predictor->ready()) frame.predicted = predictor->predict();
        done = Clock::now();
        frame.inference_ms = milliseconds(began, done);
        simulation_ms.push_back(frame.simulation_ms);
        projection_ms.push_back(frame.projection_ms);
        inference_ms.push_back(frame.inference_ms);
        perception_ms.push_back(milliseconds(frame.due, done));
        perceived_at.push_back(done);
        std::optional<std::vector<std::uint8_t>> shown_mask;
        if (frame.predicted) {
          const std::vector<std::uint8_t>& mask = frame.predicted->mask;
          score.add(frame.truth_mask, frame.predicted->argmax_mask, mask, person_point_count(frame.points));
          result.predicted_frames.push_back(frame.index);
          std::vector<std::uint8_t> png(mask.size());
          std::transform(mask.begin(), mask.end(), png.begin(),
                         [](std::uint8_t v) { return static_cast<std::uint8_t>(v ? 255 : 0); });
          infer::write_gray8_png(out / "masks" / (frame_folder_name(frame.index) + ".png"), infer::kMaskSize,
                                 infer::kMaskSize, png);
          shown_mask = std::move(frame.predicted->mask);
        }
        latest.publish({frame.index, frame.due, std::move(frame.points), std::move(shown_mask)});
      }
      latest.finish();
    } catch (...) {
      fail(std::current_exception());
    }
  });

  std::thread viewer_stage([&] {
    try {
      setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
      tbb::task_arena one_thread(1);
      // The GL context lives on the thread that draws with it.
      render::PanelRenderer renderer(render::PanelOptions{});
      render::LayoutOptions layout;
      while (std::optional<ViewerJob> job = latest.take()) {
        const Clock::time_point began = Clock::now();
        std::optional<render::FrameData> data;
        one_thread.execute([&] {
          // The world posed for the frame, without its radar: the points are perception's.
          sim::SimulatedFrame posed = viewer_simulator.pose(job->index);
          posed.radar.points = std::move(job->points);
          std::optional<cv::Mat1b> mask;
          LabelImage labels;  // the strip shows the ground truth only where there is no prediction
          if (job->predicted) {
            mask = cv::Mat1b(infer::kMaskSize, infer::kMaskSize);
            std::transform(job->predicted->begin(), job->predicted->end(), mask->begin(),
                           [](std::uint8_t v) { return static_cast<std::uint8_t>(v ? 255 : 0); });
          } else {
            labels = viewer_simulator.thermal_labels(posed);
          }
          data = render::frame_from_memory(nlohmann::json::parse(frame_json(viewer_simulator, posed).dump()), job->index,
                                           viewer_simulator.camera_image(posed), viewer_simulator.thermal_image(posed),
                                           std::move(labels), posed.radar.points, std::move(mask));
        });
        const Clock::time_point imaged = Clock::now();
        last_strip = render::figure1_strip(renderer, *data, layout);
        last_shown = job->index;
        const Clock::time_point shown = Clock::now();
        images_ms.push_back(milliseconds(began, imaged));
        rendering_ms.push_back(milliseconds(imaged, shown));
        display_ms.push_back(milliseconds(job->due, shown));
      }
    } catch (...) {
      fail(std::current_exception());
    }
  });
  simulation_stage.join();
  inference_stage.join();
  viewer_stage.join();
  failure.rethrow_if_set();
  if (result.predicted_frames.empty()) throw std::runtime_error("no frame got a prediction");
  if (last_shown != frames - 1) throw std::logic_error("the viewer did not show the last frame");

  result.frames = frames;
  result.target_hz = rate_hz;
  const double span_s = frames > 1 ? milliseconds(perceived_at.front(), perceived_at.back()) / 1000.0 : 0.0;
  result.achieved_hz = span_s > 0 ? static_cast<double>(frames - 1) / span_s : 0.0;
  const double wall_s = milliseconds(start, Clock::now()) / 1000.0;
  result.shown_frames = static_cast<int>(rendering_ms.size());
  result.shown_hz = wall_s > 0 ? static_cast<double>(result.shown_frames) / wall_s : 0.0;
  if (rate_hz > 0) {
    const double period_ms = 1000.0 / rate_hz;
    result.late_frames = static_cast<int>(
        std::count_if(perception_ms.begin(), perception_ms.end(), [&](double ms) { return ms > period_ms; }));
  }
  result.stages = {latency_of("simulation", simulation_ms), latency_of("projection", projection_ms),
                   latency_of("inference", inference_ms),   latency_of("perception", perception_ms),
                   latency_of("images", images_ms),         latency_of("rendering", rendering_ms),
                   latency_of("display", display_ms)};

  result.person = score.person();
  result.person_threshold = predictor->person_threshold();
  result.decision = score.decision();
  result.metrics = score.metrics_json();
  result.metrics["scene"] = request.scene.string();
  result.metrics["checkpoint"] = request.checkpoint.string();
  result.metrics["variant"] = result.model.variant;
  result.metrics["width"] = result.model.width;
  result.metrics["first_predicted_frame"] = result.predicted_frames.front();
  write_file_atomically(out / "metrics.json", result.metrics.dump(2) + "\n");

  nlohmann::json stages = nlohmann::json::object();
  for (const StageLatency& s : result.stages) stages[s.stage] = to_json(s);
  result.live = {{"scene", request.scene.string()},
                 {"checkpoint", request.checkpoint.string()},
                 {"frames", frames},
                 {"target_hz", rate_hz},
                 {"achieved_hz", result.achieved_hz},
                 {"late_frames", result.late_frames},
                 {"shown_frames", result.shown_frames},
                 {"shown_hz", result.shown_hz},
                 {"skipped_by_viewer", latest.skipped()},
                 {"wall_s", wall_s},
                 {"cores", std::thread::hardware_concurrency()},
                 {"stages_ms", stages}};
  write_file_atomically(out / "live.json", result.live.dump(2) + "\n");
  render::write_strip_png(out / "strip.png", last_strip);
  return result;
}

const StageLatency& LiveResult::stage(const std::string& name) const {
  for (const StageLatency& s : stages) {
    if (s.stage == name) return s;
  }
  throw std::logic_error("no live stage " + name);
}

std::string latency_table(const LiveResult& result) {
  std::string out = "stage          mean ms   p50 ms   p95 ms   max ms\n";
  // perception is the sum of the rows above it and their waits; display likewise for the viewer.
  char line[160];
  for (const StageLatency& s : result.stages) {
    std::snprintf(line, sizeof line, "%-12s %9.1f %8.1f %8.1f %8.1f\n", s.stage.c_str(), s.mean_ms, s.p50_ms, s.p95_ms,
                  s.max_ms);
    out += line;
  }
  return out;
}

}  // namespace radar4d::app
