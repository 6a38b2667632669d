// The radar→thermal calibration file for radar-frame recordings (`radar4d project --calib`),
// YAML, version 1. `simulate` and `generate` write one beside their outputs so every synthetic
// sequence can be reprojected exactly; users write one for their rig. The format (documented in
// docs/calibration.md):
//
//   version: 1
//   thermal:                       # pinhole intrinsics, OpenCV convention, no distortion
//     width_px: 640
//     height_px: 512
//     fx_px: 772.55
//     fy_px: 772.55
//     cx_px: 319.5
//     cy_px: 255.5
//   thermal_from_radar:            # maps radar-frame points (REP 103) into the optical frame
//     rotation: [[0, -1, 0], [0, 0, -1], [1, 0, 0]]   # row-major 3 × 3, orthonormal, det +1
//     translation_m: [0.0, 0.1, 0.0]
//
// Unknown keys, missing keys, a non-orthonormal rotation or impossible intrinsics are errors
// naming the file and line.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include "core/calibration.hpp"

namespace radar4d::infer {

struct ThermalCalibration {
  PinholeIntrinsics intrinsics;
  Eigen::Isometry3d thermal_from_radar = Eigen::Isometry3d::Identity();
};

ThermalCalibration read_calibration_file(const std::filesystem::path& file);

// The file's text; doubles with 17 significant digits so a written calibration reads back exactly.
std::string calibration_yaml(const ThermalCalibration& calibration);
// Written to a temporary name and renamed into place.
void write_calibration_file(const std::filesystem::path& file, const ThermalCalibration& calibration);

}  // namespace radar4d::infer
