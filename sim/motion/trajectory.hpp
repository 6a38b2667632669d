// Piecewise-linear trajectories in time: the ego platform (position and roll–pitch–yaw) and
// people's paths (position, heading along the path). Velocities are the exact derivatives of
// the interpolation, not finite differences. Before the first and after the last key the
// pose holds still.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace radar4d::sim {

struct PoseKey {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();
};

struct PoseSample {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_rate_radps = Eigen::Vector3d::Zero();
};

class PoseTrajectory {
 public:
  PoseTrajectory() : keys_{PoseKey{}} {}
  // Keys must be non-empty with strictly increasing times (checked by the scene loader).
  explicit PoseTrajectory(std::vector<PoseKey> keys);

  PoseSample at(double t_s) const;
  const std::vector<PoseKey>& keys() const { return keys_; }

 private:
  std::vector<PoseKey> keys_;
};

}  // namespace radar4d::sim

namespace radar4d::sim {

struct PathKey {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

struct PathSample {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  double heading_rad = 0.0;  // direction the body faces, 0 = +x, counter-clockwise
};

// A person's path. The body faces along the horizontal direction of the current segment
// (a segment without horizontal motion keeps the heading of the nearest moving segment before
// it, else after it), unless a fixed heading is given.
class PathTrajectory {
 public:
  PathTrajectory() : keys_{PathKey{}} {}
  PathTrajectory(std::vector<PathKey> keys, std::optional<double> fixed_heading_rad);

  PathSample at(double t_s) const;
  const std::vector<PathKey>& keys() const { return keys_; }
  const std::optional<double>& fixed_heading_rad() const { return fixed_heading_rad_; }

 private:
  std::vector<PathKey> keys_;
  std::optional<double> fixed_heading_rad_;
  std::vector<double> segment_heading_rad_;  // one per segment, gaps filled as documented
};

}  // namespace radar4d::sim
