// The rays of one radar frame (radar-model.md step 2): a jittered grid over the field of view,
// finer than the beam, plus finer grids over people's angular boxes so small or far people are
// sampled. The grids partition the field of view exactly (a base ray that falls inside a box
// is dropped, a box ray inside an earlier box is dropped), and each ray carries the solid
// angle of its stratum, so sums over rays are unbiased estimates of integrals over the view.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/random.hpp"
#include "sim/radar/radar_params.hpp"

namespace radar4d::sim {

struct RadarRay {
  Eigen::Vector3f direction;  // unit, radar frame
  float azimuth_rad;
  float elevation_rad;
  float solid_angle_sr;
};

// An axis-aligned box in (azimuth, elevation), radians.
struct AngularBox {
  double az_min_rad, az_max_rad, el_min_rad, el_max_rad;
  bool contains(double az, double el) const {
    return az >= az_min_rad && az < az_max_rad && el >= el_min_rad && el < el_max_rad;
  }
};

// The angular box (clipped to the field of view, with a small margin) that a world-frame
// box subtends from the radar; empty when the radar is inside it or it is not in front.
std::optional<AngularBox> angular_box_of(std::span<const Eigen::Vector3d> corners_radar_frame,
                                         const RadarParams& params);

// Rays for one frame. `jitter` supplies the stratified offsets.
std::vector<RadarRay> generate_radar_rays(const RadarParams& params, const CounterRng& jitter,
                                          std::span<const AngularBox> person_boxes);

}  // namespace radar4d::sim
