// One frame of a `radar4d simulate` (or `run`) output folder, read and checked for rendering:
// DIR/frames/<000012>/ with camera.png, thermal.png, labels.png, radar.pcd, frame.json and,
// when inference wrote it, mask_pred.png; the scene's name and tags from frame.json or
// DIR/scene.yaml.
#pragma once

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/calibration.hpp"
#include "core/image.hpp"
#include "core/label_image.hpp"
#include "core/radar_point.hpp"

namespace radar4d::render {

// One camera of the rig as frame.json gives it.
struct FrameCamera {
  PinholeIntrinsics intrinsics;
  Eigen::Isometry3d body_from_optical = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d optical_from_radar = Eigen::Isometry3d::Identity();
};

struct FrameCalibration {
  FrameCamera thermal;
  FrameCamera camera;  // the color camera
  Eigen::Isometry3d body_from_radar = Eigen::Isometry3d::Identity();
};

// A person's (or dummy's) world-frame bounding box in this frame.
struct PersonBox {
  int instance = 0;     // person id: the labels' and the radar points' `instance`
  std::string kind;     // "person", "dummy", ...
  std::string action;   // "stand", "walk", ...
  Eigen::Vector3d min_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_world_m = Eigen::Vector3d::Zero();
};

struct FrameData {
  std::filesystem::path run_folder;  // DIR
  std::filesystem::path folder;      // DIR/frames/000012
  int frame = 0;
  double time_s = 0.0;
  std::string scene;                             // the scene's name ("" when unknown)
  std::map<std::string, std::string> scene_tags;  // environment, motion, visibility, ...

  Rgb8Image camera;          // camera.png, the color camera's size
  TemperatureImage thermal;  // thermal.png, kelvin, the thermal camera's size
  LabelImage labels;         // labels.png, person ids in the thermal camera's frame
  std::vector<RadarPoint> radar_points;  // radar.pcd, radar frame
  std::optional<cv::Mat1b> mask_pred;    // mask_pred.png (person 255), any size

  FrameCalibration calibration;
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();  // the ego pose
  std::vector<PersonBox> people;

  // World to a camera's optical frame at this frame's ego pose.
  Eigen::Isometry3d optical_from_world(const FrameCamera& camera_calibration) const {
    return (world_from_body * camera_calibration.body_from_optical).inverse();
  }
};

// The frame numbers DIR/frames/ holds (folders named by a decimal counter), sorted. InputError
// naming DIR when it is not a folder or has no frames/ folder.
std::vector<int> frames_in(const std::filesystem::path& dir);

// Reads and checks one frame. InputError naming the file on bad input: a missing folder or
// frame ("no frame 12 (it has 0–9)"), a missing, unreadable or corrupt file, a frame.json
// without the calibration, or an image whose size differs from frame.json's intrinsics
// ("camera.png is 320×256 but frame.json says 640×512").
FrameData read_frame(const std::filesystem::path& dir, int frame);

// A frame made in memory (radar4d run --live) rather than read from a folder: `frame_json` is
// what frame.json would hold (app/frame_json.hpp), the rest as read_frame() would read it.
// InputError for metadata that lacks what rendering needs.
FrameData frame_from_memory(const nlohmann::json& frame_json, int frame, Rgb8Image camera, TemperatureImage thermal,
                            LabelImage labels, std::vector<RadarPoint> radar_points,
                            std::optional<cv::Mat1b> mask_pred);

// "0–9", "0–4, 7, 9–12", "none": how the error messages list the frames a folder has.
std::string describe_frames(const std::vector<int>& frames);

}  // namespace radar4d::render
