// One radar frame end to end (radar-model.md steps 1–7 and 9): pose the world at the frame
// time, cast the jittered rays from the radar, turn hits into echoes and echoes into points.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <vector>

#include "core/calibration.hpp"
#include "core/image.hpp"
#include "core/label_image.hpp"
#include "core/radar_point.hpp"
#include "sim/geometry/ray_caster.hpp"
#include "sim/radar/particle_radar.hpp"
#include "sim/radar/radar_model.hpp"
#include "sim/scene/scene.hpp"
#include "sim/world/world.hpp"

namespace radar4d::sim {

struct StageTimings {
  double pose_s = 0;    // people placed, their BVHs rebuilt
  double rays_s = 0;    // ray generation
  double cast_s = 0;    // Embree
  double radar_s = 0;   // echoes, cells, detection
  double particles_s = 0;  // volume clutter: beam-centre occlusion rays and clutter cells (within radar_s)
};

struct SimulatedFrame {
  RadarFrame radar;
  EgoState ego;
  Eigen::Isometry3d world_from_radar = Eigen::Isometry3d::Identity();
  Eigen::Vector3d radar_velocity_mps = Eigen::Vector3d::Zero();  // world frame, includes ω × lever arm
  DetectionStats detection;
  VolumeClutterStats clutter;
  size_t rays = 0;
  size_t hits = 0;
  StageTimings timings;
};

struct SimulatorOptions {
  RayCasterOptions caster;
  // When set, replaces the scene's seed.
  std::optional<std::uint64_t> seed;
};

class Simulator {
 public:
  // Loads every mesh; InputError when one cannot be read.
  Simulator(const Scene& scene, const SimulatorOptions& options = {});

  // Deterministic in (scene, seed, frame); frames may be simulated in any order.
  SimulatedFrame simulate(int frame);
  // The world posed for `frame` as simulate() poses it (ego state, radar pose and velocity, the
  // people), without the radar: its RadarFrame has no points, its ray and detection counts are 0.
  // For consumers that have the frame's points already and want its images (thermal_labels,
  // camera_image and thermal_image accept the result).
  SimulatedFrame pose(int frame);

  // The thermal camera's person-id image (labels.png) of `frame`, ray cast through the world as
  // simulate() posed it. std::logic_error unless `frame` is the last frame simulated.
  LabelImage thermal_labels(const SimulatedFrame& frame) const;
  // The same image with only `only_pixels` labelled (LabelCameraOptions::only_pixels), each as in
  // the full image: for consumers that sample it, such as the Dataset4d mask.
  LabelImage thermal_labels(const SimulatedFrame& frame, const std::vector<std::uint32_t>& only_pixels) const;
  // The color camera's image (camera.png) and the thermal camera's apparent temperatures
  // (thermal.png) of `frame` (sim/camera/camera_images.hpp), with the scene's ambient and the
  // run's seed; the same guard as thermal_labels.
  Rgb8Image camera_image(const SimulatedFrame& frame) const;
  TemperatureImage thermal_image(const SimulatedFrame& frame) const;

  EgoState ego_state(double t_s) const;
  const SensorCalibration& calibration() const { return calibration_; }
  const Scene& scene() const { return scene_; }
  std::uint64_t seed() const { return seed_; }
  const World& world() const { return world_; }
  // The world-frame rays of the last simulate() call (for benchmarks that replay them).
  const std::vector<Ray>& last_rays() const { return rays_; }

 private:
  const Scene& scene_;
  std::uint64_t seed_;
  World world_;
  RadarModel model_;
  SensorCalibration calibration_;
  std::vector<Ray> rays_;
  std::vector<RayHit> hits_;
  std::vector<BeamCentre> beam_centres_;  // for volume clutter
  std::optional<double> posed_time_s_;  // the time the world was last posed at by simulate()

  // std::logic_error naming `what` unless `frame` is the frame the world is posed for.
  void check_posed_for(const SimulatedFrame& frame, const char* what) const;
};

// The calibration the scene's rig defines (mounts in the body frame, pinhole intrinsics).
SensorCalibration calibration_of(const SensorRig& rig);

}  // namespace radar4d::sim
