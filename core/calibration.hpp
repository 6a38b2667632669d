// Sensor calibration and ego state: plain data shared by the simulator, the heatmap projection
// (radar→thermal) and the renderer. Transforms are named target_from_source, so
// `p_thermal = thermal_from_radar * p_radar`.
#pragma once

#include <Eigen/Geometry>

namespace radar4d {

// Pinhole intrinsics in OpenCV's convention: pixel centres at integer coordinates, so the
// principal point of a centred camera is ((w − 1)/2, (h − 1)/2) and the image spans
// [−0.5, w − 0.5]. No distortion.
struct PinholeIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0;
  double fy_px = 0;
  double cx_px = 0;
  double cy_px = 0;

  // A centred camera with square pixels whose image edges lie at ±hfov/2.
  static PinholeIntrinsics from_hfov(int width_px, int height_px, double hfov_rad) {
    PinholeIntrinsics k;
    k.width_px = width_px;
    k.height_px = height_px;
    k.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
    k.fy_px = k.fx_px;
    k.cx_px = 0.5 * (width_px - 1);
    k.cy_px = 0.5 * (height_px - 1);
    return k;
  }
  double hfov_rad() const { return 2.0 * std::atan(0.5 * width_px / fx_px); }
  double vfov_rad() const { return 2.0 * std::atan(0.5 * height_px / fy_px); }
};

// Body frame (REP 103) to the optical frame of a camera mounted with identity rotation:
// optical z = body x (forward), optical x = −body y (right), optical y = −body z (down).
inline Eigen::Matrix3d optical_from_body_axes() {
  Eigen::Matrix3d r;
  r << 0, -1, 0,  //
      0, 0, -1,   //
      1, 0, 0;
  return r;
}

struct CameraCalibration {
  PinholeIntrinsics intrinsics;
  Eigen::Isometry3d body_from_mount = Eigen::Isometry3d::Identity();  // mount frame, REP 103 axes
  // The optical frame (z forward, x right, y down) of the camera.
  Eigen::Isometry3d body_from_optical() const {
    Eigen::Isometry3d mount_from_optical = Eigen::Isometry3d::Identity();
    mount_from_optical.linear() = optical_from_body_axes().transpose();
    return body_from_mount * mount_from_optical;
  }
};

struct SensorCalibration {
  Eigen::Isometry3d body_from_radar = Eigen::Isometry3d::Identity();
  CameraCalibration thermal;
  CameraCalibration camera;

  Eigen::Isometry3d thermal_from_radar() const {
    return thermal.body_from_optical().inverse() * body_from_radar;
  }
  Eigen::Isometry3d camera_from_radar() const {
    return camera.body_from_optical().inverse() * body_from_radar;
  }
};

// The platform's state at one instant, in the world frame.
struct EgoState {
  double time_s = 0.0;
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();             // of the body origin
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  // world frame

  // Velocity of a point rigidly attached to the body at body-frame position p_body:
  // v + ω × r, with r the lever arm rotated into the world.
  Eigen::Vector3d velocity_of(const Eigen::Vector3d& p_body) const {
    return velocity_mps + angular_velocity_radps.cross(world_from_body.linear() * p_body);
  }
};

}  // namespace radar4d
