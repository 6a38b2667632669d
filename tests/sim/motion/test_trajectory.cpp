// Trajectories: positions interpolate, velocities are exact derivatives, and the angular
// velocity from roll–pitch–yaw rates matches the rotation's numerical derivative.
#include <gtest/gtest.h>

#include "core/rotation.hpp"
#include "sim/motion/trajectory.hpp"

namespace radar4d::sim {
namespace {

TEST(PoseTrajectory, InterpolatesAndDifferentiates) {
  const PoseTrajectory trajectory({PoseKey{0.0, {0, 0, 0}, {0, 0, 0}}, PoseKey{2.0, {4, 2, 0}, {0, 0, 1}},
                                   PoseKey{3.0, {4, 2, 0}, {0, 0, 1}}});
  const PoseSample mid = trajectory.at(1.0);
  EXPECT_TRUE(mid.position_m.isApprox(Eigen::Vector3d(2, 1, 0)));
  EXPECT_TRUE(mid.velocity_mps.isApprox(Eigen::Vector3d(2, 1, 0)));
  EXPECT_NEAR(mid.rpy_rate_radps.z(), 0.5, 1e-12);
  // At a key, the motion that follows it.
  EXPECT_TRUE(trajectory.at(0.0).velocity_mps.isApprox(Eigen::Vector3d(2, 1, 0)));
  EXPECT_TRUE(trajectory.at(2.5).velocity_mps.isZero());
  EXPECT_TRUE(trajectory.at(9.0).position_m.isApprox(Eigen::Vector3d(4, 2, 0)));
  EXPECT_TRUE(trajectory.at(9.0).velocity_mps.isZero());
  EXPECT_TRUE(trajectory.at(-1.0).velocity_mps.isZero());
}

TEST(Rotation, AngularVelocityMatchesTheNumericalDerivative) {
  const Eigen::Vector3d rpy(0.3, -0.2, 1.1), rates(0.7, -0.4, 0.9);
  const double dt = 1e-6;
  const Eigen::Matrix3d r0 = rotation_from_rpy(rpy - rates * dt), r1 = rotation_from_rpy(rpy + rates * dt);
  const Eigen::Matrix3d skew = (r1 - r0) / (2 * dt) * rotation_from_rpy(rpy).transpose();
  const Eigen::Vector3d numeric(skew(2, 1), skew(0, 2), skew(1, 0));
  EXPECT_TRUE(angular_velocity_from_rpy_rates(rpy, rates).isApprox(numeric, 1e-6));
  EXPECT_TRUE(rpy_from_rotation(rotation_from_rpy(rpy)).isApprox(rpy, 1e-12));
}

TEST(PathTrajectory, FacesAlongThePathUnlessAHeadingIsGiven) {
  const PathTrajectory path({PathKey{0, {0, 0, 0}}, PathKey{1, {0, 2, 0}}, PathKey{2, {0, 2, 0}}, PathKey{3, {-3, 2, 0}}},
                            std::nullopt);
  EXPECT_NEAR(path.at(0.5).heading_rad, M_PI / 2, 1e-12);
  EXPECT_TRUE(path.at(0.5).velocity_mps.isApprox(Eigen::Vector3d(0, 2, 0)));
  EXPECT_NEAR(path.at(1.5).heading_rad, M_PI / 2, 1e-12);  // standing still keeps the heading
  EXPECT_NEAR(std::abs(path.at(2.5).heading_rad), M_PI, 1e-12);
  const PathTrajectory fixed({PathKey{0, {0, 0, 0}}, PathKey{1, {1, 0, 0}}}, 0.25);
  EXPECT_DOUBLE_EQ(fixed.at(0.5).heading_rad, 0.25);
}

}  // namespace
}  // namespace radar4d::sim
