// Pinhole projection for the panels: radar points and people's world boxes into a camera's
// image, at the panel's size. Exposed so tests and goldens compare projected data numerically,
// before any colormapping.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstddef>
#include <optional>
#include <vector>

#include "core/calibration.hpp"
#include "core/radar_point.hpp"

namespace radar4d::render {

// Points closer to the camera plane than this (or behind it) are not projected.
inline constexpr double kMinDepthM = 0.05;

// The intrinsics of the same camera for an image scaled to width × height (pixel centres stay
// at integers: c' = (c + 0.5)·s − 0.5).
PinholeIntrinsics scaled_intrinsics(const PinholeIntrinsics& k, int width_px, int height_px);

// (u, v) of an optical-frame point (z forward, x right, y down); nullopt when z < min_depth_m.
std::optional<Eigen::Vector2d> project(const PinholeIntrinsics& k, const Eigen::Vector3d& p_optical,
                                       double min_depth_m = kMinDepthM);

struct ProjectedPoint {
  std::size_t index = 0;   // into the radar points
  double u_px = 0;
  double v_px = 0;
  double distance_m = 0;   // from the camera's optical centre
};

// The points in front of the camera whose centre falls inside the image
// ([−0.5, w − 0.5) × [−0.5, h − 0.5)), sorted back to front: far first, ties in input order.
std::vector<ProjectedPoint> project_radar_points(const std::vector<RadarPoint>& points,
                                                 const Eigen::Isometry3d& optical_from_radar,
                                                 const PinholeIntrinsics& k);

// The image rectangle (whole pixels, clamped to the image) that a world-frame axis-aligned box
// covers: its 12 edges clipped to the near plane, projected, bounded. nullopt when no part of
// the box is in front of the camera or its rectangle misses the image.
std::optional<cv::Rect> project_box(const Eigen::Vector3d& min_world_m, const Eigen::Vector3d& max_world_m,
                                    const Eigen::Isometry3d& optical_from_world, const PinholeIntrinsics& k);

}  // namespace radar4d::render
