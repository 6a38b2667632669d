#include "sim/motion/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace radar4d::sim {

PoseTrajectory::PoseTrajectory(std::vector<PoseKey> keys) : keys_(std::move(keys)) {
  if (keys_.empty()) throw std::logic_error("PoseTrajectory needs at least one key");
  for (size_t i = 1; i < keys_.size(); ++i) {
    if (!(keys_[i].t_s > keys_[i - 1].t_s)) {
      throw std::logic_error("PoseTrajectory key times must increase strictly");
    }
  }
}

PoseSample PoseTrajectory::at(double t_s) const {
  PoseSample sample;
  if (keys_.size() == 1 || t_s < keys_.front().t_s) {
    sample.position_m = keys_.front().position_m;
    sample.rpy_rad = keys_.front().rpy_rad;
    return sample;
  }
  if (t_s >= keys_.back().t_s) {
    sample.position_m = keys_.back().position_m;
    sample.rpy_rad = keys_.back().rpy_rad;
    return sample;
  }
  // The segment [k0, k1) that contains t: a key time belongs to the segment it starts, so
  // the velocity at a key is that of the motion that follows it.
  const auto upper = std::upper_bound(keys_.begin(), keys_.end(), t_s,
                                      [](double t, const PoseKey& key) { return t < key.t_s; });
  const PoseKey& k1 = *upper;
  const PoseKey& k0 = *(upper - 1);
  const double duration_s = k1.t_s - k0.t_s;
  const double alpha = (t_s - k0.t_s) / duration_s;
  sample.position_m = k0.position_m + alpha * (k1.position_m - k0.position_m);
  sample.rpy_rad = k0.rpy_rad + alpha * (k1.rpy_rad - k0.rpy_rad);
  sample.velocity_mps = (k1.position_m - k0.position_m) / duration_s;
  sample.rpy_rate_radps = (k1.rpy_rad - k0.rpy_rad) / duration_s;
  return sample;
}

}  // namespace radar4d::sim

namespace radar4d::sim {

PathTrajectory::PathTrajectory(std::vector<PathKey> keys, std::optional<double> fixed_heading_rad)
    : keys_(std::move(keys)), fixed_heading_rad_(fixed_heading_rad) {
  if (keys_.empty()) throw std::logic_error("PathTrajectory needs at least one key");
  for (size_t i = 1; i < keys_.size(); ++i) {
    if (!(keys_[i].t_s > keys_[i - 1].t_s)) {
      throw std::logic_error("PathTrajectory key times must increase strictly");
    }
  }
  const size_t segments = keys_.size() - 1;
  std::vector<std::optional<double>> own(segments);
  for (size_t i = 0; i < segments; ++i) {
    const Eigen::Vector3d d = keys_[i + 1].position_m - keys_[i].position_m;
    if (std::hypot(d.x(), d.y()) > 1e-9) own[i] = std::atan2(d.y(), d.x());
  }
  segment_heading_rad_.assign(segments, 0.0);
  for (size_t i = 0; i < segments; ++i) {
    std::optional<double> heading = own[i];
    for (size_t j = i; !heading && j-- > 0;) heading = own[j];
    for (size_t j = i + 1; !heading && j < segments; ++j) heading = own[j];
    segment_heading_rad_[i] = heading.value_or(0.0);
  }
}

PathSample PathTrajectory::at(double t_s) const {
  PathSample sample;
  size_t segment = 0;
  if (keys_.size() == 1 || t_s < keys_.front().t_s) {
    sample.position_m = keys_.front().position_m;
  } else if (t_s >= keys_.back().t_s) {
    sample.position_m = keys_.back().position_m;
    segment = keys_.size() - 2;
  } else {
    const auto upper = std::upper_bound(keys_.begin(), keys_.end(), t_s,
                                        [](double t, const PathKey& key) { return t < key.t_s; });
    segment = static_cast<size_t>(upper - keys_.begin()) - 1;
    const PathKey& k0 = keys_[segment];
    const PathKey& k1 = keys_[segment + 1];
    const double duration_s = k1.t_s - k0.t_s;
    const double alpha = (t_s - k0.t_s) / duration_s;
    sample.position_m = k0.position_m + alpha * (k1.position_m - k0.position_m);
    sample.velocity_mps = (k1.position_m - k0.position_m) / duration_s;
  }
  if (fixed_heading_rad_) {
    sample.heading_rad = *fixed_heading_rad_;
  } else if (!segment_heading_rad_.empty()) {
    sample.heading_rad = segment_heading_rad_[segment];
  }
  return sample;
}

}  // namespace radar4d::sim
