#include "sim/simulator.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <stdexcept>
#include <string>

#include "core/random.hpp"
#include "core/rotation.hpp"
#include "core/stopwatch.hpp"
#include "sim/camera/camera_images.hpp"
#include "sim/camera/label_camera.hpp"
#include "sim/radar/ray_grid.hpp"

namespace radar4d::sim {
namespace {

constexpr size_t kEchoBlock = 1024;

CameraCalibration camera_of(const CameraSpec& spec) {
  CameraCalibration c;
  c.intrinsics = PinholeIntrinsics::from_hfov(spec.width_px, spec.height_px, deg_to_rad(spec.hfov_deg));
  c.body_from_mount = spec.mount.isometry();
  return c;
}

}  // namespace

SensorCalibration calibration_of(const SensorRig& rig) {
  SensorCalibration c;
  c.body_from_radar = rig.radar.mount.isometry();
  c.thermal = camera_of(rig.thermal);
  c.camera = camera_of(rig.camera);
  return c;
}

Simulator::Simulator(const Scene& scene, const SimulatorOptions& options)
    : scene_(scene),
      seed_(options.seed.value_or(scene.seed)),
      world_(scene, options.caster),
      model_(scene.sensors.radar.params),
      calibration_(calibration_of(scene.sensors)),
      beam_centres_(beam_centres(scene.sensors.radar.params)) {}

EgoState Simulator::ego_state(double t_s) const {
  const PoseSample pose = scene_.ego.at(t_s);
  EgoState ego;
  ego.time_s = t_s;
  ego.world_from_body = Eigen::Isometry3d::Identity();
  ego.world_from_body.translate(pose.position_m);
  ego.world_from_body.rotate(rotation_from_rpy(pose.rpy_rad));
  ego.velocity_mps = pose.velocity_mps;
  ego.angular_velocity_radps = angular_velocity_from_rpy_rates(pose.rpy_rad, pose.rpy_rate_radps);
  return ego;
}

void Simulator::check_posed_for(const SimulatedFrame& frame, const char* what) const {
  // The world holds one pose at a time; images of any other frame would show people elsewhere.
  if (!posed_time_s_ || *posed_time_s_ != frame.ego.time_s) {
    throw std::logic_error(std::string(what) + ": frame " + std::to_string(frame.radar.frame_index) +
                           " is not the frame last simulated");
  }
}

LabelImage Simulator::thermal_labels(const SimulatedFrame& frame) const {
  check_posed_for(frame, "thermal_labels");
  return render_person_labels(world_, calibration_.thermal, frame.ego.world_from_body);
}

LabelImage Simulator::thermal_labels(const SimulatedFrame& frame, const std::vector<std::uint32_t>& only_pixels) const {
  check_posed_for(frame, "thermal_labels");
  LabelCameraOptions options;
  options.only_pixels = only_pixels;
  return render_person_labels(world_, calibration_.thermal, frame.ego.world_from_body, options);
}

Rgb8Image Simulator::camera_image(const SimulatedFrame& frame) const {
  check_posed_for(frame, "camera_image");
  return render_color_image(world_, calibration_.camera, frame.ego.world_from_body, {}, scene_.particles);
}

TemperatureImage Simulator::thermal_image(const SimulatedFrame& frame) const {
  check_posed_for(frame, "thermal_image");
  return render_thermal_image(world_, calibration_.thermal, frame.ego.world_from_body, scene_.ambient_c, seed_,
                              static_cast<std::uint64_t>(frame.radar.frame_index), {}, scene_.particles);
}

SimulatedFrame Simulator::pose(int frame) {
  const auto start = std::chrono::steady_clock::now();
  SimulatedFrame out;
  const double t_s = scene_.frame_time_s(frame);
  out.radar.frame_index = frame;
  out.radar.time_s = t_s;
  out.ego = ego_state(t_s);
  out.world_from_radar = out.ego.world_from_body * calibration_.body_from_radar;
  out.radar_velocity_mps = out.ego.velocity_of(calibration_.body_from_radar.translation());
  world_.pose(t_s);
  posed_time_s_ = t_s;
  out.timings.pose_s = seconds_since(start);
  return out;
}

SimulatedFrame Simulator::simulate(int frame) {
  using clock = std::chrono::steady_clock;
  SimulatedFrame out = pose(frame);
  const RadarParams& params = model_.params();

  auto start = clock::now();
  const Eigen::Isometry3d radar_from_world = out.world_from_radar.inverse();
  std::vector<AngularBox> boxes;
  for (size_t i = 0; i < world_.person_count(); ++i) {
    const WorldBox& box = world_.person_box(i);
    std::array<Eigen::Vector3d, 8> corners;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? box.max_m.x() : box.min_m.x(), (c & 2) ? box.max_m.y() : box.min_m.y(),
                                   (c & 4) ? box.max_m.z() : box.min_m.z());
      corners[static_cast<size_t>(c)] = radar_from_world * corner;
    }
    if (auto angular = angular_box_of(corners, params)) boxes.push_back(*angular);
  }
  const CounterRng jitter(seed_, static_cast<std::uint64_t>(frame), RandomStream::kRayJitter);
  const std::vector<RadarRay> radar_rays = generate_radar_rays(params, jitter, boxes);
  const Eigen::Matrix3f world_from_radar_rotation = out.world_from_radar.linear().cast<float>();
  const Eigen::Vector3f origin = out.world_from_radar.translation().cast<float>();
  rays_.resize(radar_rays.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays_.size(), kEchoBlock), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      // t starts near 0 so surfaces nearer than range_min still occlude; their echoes are dropped.
      rays_[i] = Ray{origin, world_from_radar_rotation * radar_rays[i].direction, 1e-3f,
                     static_cast<float>(params.range_max_m)};
    }
  });
  hits_.resize(rays_.size());
  out.timings.rays_s = seconds_since(start);

  start = clock::now();
  world_.caster().intersect(rays_, hits_);
  out.timings.cast_s = seconds_since(start);

  start = clock::now();
  std::vector<std::optional<Echo>> echoes(rays_.size());
  const Eigen::Vector3d sensor_velocity = out.radar_velocity_mps;
  const std::vector<ParticleVolume>& volumes = scene_.particles;
  const Eigen::Vector3d origin_d = out.world_from_radar.translation();
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, rays_.size(), kEchoBlock),
      [&](const tbb::blocked_range<size_t>& range) {
        for (size_t i = range.begin(); i != range.end(); ++i) {
          const RayHit& hit = hits_[i];
          if (!hit.hit()) continue;
          const SurfacePoint surface = world_.surface(hit);
          const Eigen::Vector3d d = rays_[i].direction.cast<double>();
          const double cos_incidence = std::abs(static_cast<double>(hit.normal.dot(rays_[i].direction)));
          const double radial = (surface.velocity_mps - sensor_velocity).dot(d);
          const RadarRay& ray = radar_rays[i];
          // Step 6: two-way attenuation along the path through particle volumes up to the hit.
          const double attenuation_db = volumes.empty() ? 0.0 : two_way_attenuation_db(volumes, origin_d, d, hit.t_m);
          echoes[i] = model_.echo(ray.direction, ray.azimuth_rad, ray.elevation_rad, ray.solid_angle_sr, hit.t_m,
                                  cos_incidence, *surface.material, radial, surface.label, surface.instance,
                                  attenuation_db);
        }
      },
      tbb::simple_partitioner());
  std::vector<Echo> valid;
  valid.reserve(echoes.size());
  for (const auto& e : echoes) {
    if (e) valid.push_back(*e);
  }
  std::vector<KeyedPoint> clutter;
  if (!volumes.empty()) {
    // Volume clutter only in front of the first surface (static world or person) along each
    // beam's centre: one ray per beam.
    const auto clutter_start = clock::now();
    std::vector<Ray> beam_rays(beam_centres_.size());
    for (size_t k = 0; k < beam_rays.size(); ++k) {
      beam_rays[k] = Ray{origin, world_from_radar_rotation * beam_centres_[k].direction.cast<float>(), 1e-3f,
                         static_cast<float>(params.range_max_m)};
    }
    std::vector<RayHit> beam_hits(beam_rays.size());
    world_.caster().intersect(beam_rays, beam_hits);
    std::vector<double> clear_range(beam_rays.size(), params.range_max_m);
    for (size_t k = 0; k < beam_hits.size(); ++k) {
      if (beam_hits[k].hit()) clear_range[k] = beam_hits[k].t_m;
    }
    clutter = volume_clutter(model_, volumes, out.world_from_radar, sensor_velocity, beam_centres_, clear_range, seed_,
                             static_cast<std::uint64_t>(frame), &out.clutter);
    out.timings.particles_s = seconds_since(clutter_start);
  }
  out.radar.points = model_.detect(valid, seed_, static_cast<std::uint64_t>(frame), &out.detection, clutter);
  out.timings.radar_s = seconds_since(start);

  out.rays = rays_.size();
  out.hits = static_cast<size_t>(std::count_if(hits_.begin(), hits_.end(), [](const RayHit& h) { return h.hit(); }));
  return out;
}

}  // namespace radar4d::sim
