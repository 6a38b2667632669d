// Roll–pitch–yaw (REP 103, fixed axes x–y–z, i.e. R = Rz(yaw)·Ry(pitch)·Rx(roll)) and the
// angular velocity that a rate of change of those angles gives.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace radar4d {

constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }

inline Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Inverse of rotation_from_rpy with pitch in [−π/2, π/2].
inline Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {roll, pitch, yaw};
}

// World-frame angular velocity of R = Rz(ψ)·Ry(θ)·Rx(φ) for angle rates (φ̇, θ̇, ψ̇):
// ω = ψ̇·z + θ̇·Rz(ψ)·y + φ̇·Rz(ψ)·Ry(θ)·x.
inline Eigen::Vector3d angular_velocity_from_rpy_rates(const Eigen::Vector3d& rpy_rad,
                                                       const Eigen::Vector3d& rpy_rate_radps) {
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()).toRotationMatrix();
  return rpy_rate_radps.z() * Eigen::Vector3d::UnitZ() +
         rpy_rate_radps.y() * (rz * Eigen::Vector3d::UnitY()) +
         rpy_rate_radps.x() * (rz * ry * Eigen::Vector3d::UnitX());
}

}  // namespace radar4d
