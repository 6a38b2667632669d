// A simulated run recorded as a ROS 1 bag (`radar4d simulate --rosbag`, `run --rosbag`), so it
// replays into a ROS stack as the real sensors would (app/bag_layout.hpp has the names). Per
// frame, stamped start + scene time:
//   /radar/points           sensor_msgs/PointCloud2, frame radar: x y z range elevation
//                           azimuth power doppler rcs (float32) label instance (uint16), 40 bytes
//                           a point, the values of radar.pcd
//   /thermal/image_raw      sensor_msgs/Image mono16, apparent temperature at 0.01 K per count
//                           (the samples of thermal.png), frame thermal_optical_frame
//   /thermal/labels         sensor_msgs/Image mono16, person ids (labels.png), same frame
//   /thermal/camera_info    sensor_msgs/CameraInfo, plumb_bob with zero distortion
//   /camera/image_raw       sensor_msgs/Image rgb8 (camera.png), frame camera_optical_frame
//   /camera/camera_info
//   /tf                     odom → base_link, the ego pose
// and once, at the start stamp, latched: /tf_static base_link → radar, base_link → thermal_link
// → thermal_optical_frame, base_link → camera_link → camera_optical_frame.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/bag_layout.hpp"
#include "app/rosbag_io.hpp"
#include "core/calibration.hpp"
#include "core/image.hpp"
#include "core/label_image.hpp"
#include "core/radar_point.hpp"

namespace CLI {
class App;  // <CLI/CLI.hpp>, which the sources that add the options include
}  // namespace CLI

namespace radar4d::app {

struct SimulationBagOptions {
  std::filesystem::path file;
  rosbag_io::StampNs start_ns = kDefaultBagStartNs;  // the stamp of scene time 0
  BagTopics topics;                                  // labels empty: no label images
  rosbag_io::Compression compression = rosbag_io::Compression::kNone;
};

// What the simulate and run commands take on the command line for it.
struct RosbagCommandLine {
  std::string file;
  std::string start_time;
  std::string compression = "none";
  BagTopics topics;
};
// --rosbag FILE, --rosbag-start-time SEC, --rosbag-compression, --radar-topic, --thermal-topic,
// --labels-topic, --camera-topic.
void add_rosbag_options(CLI::App& command, RosbagCommandLine& options);
// std::nullopt without --rosbag; UsageError for a bad start time, compression or topic name, or
// two topics that coincide.
std::optional<SimulationBagOptions> rosbag_options_from(const RosbagCommandLine& options);

// The radar points as the PointCloud2 /radar/points carries them.
rosbag_io::PointCloudMessage radar_cloud_message(const std::vector<RadarPoint>& points, rosbag_io::StampNs stamp);

class SimulationBag {
 public:
  // Opens the bag (a temporary name until finish()) and records /tf_static; UsageError when it
  // cannot be created.
  SimulationBag(const SimulationBagOptions& options, const SensorCalibration& calibration);

  // One frame at scene time `time_s` (≥ 0). `labels` may be null when options.topics.labels is
  // empty.
  void add_frame(double time_s, const EgoState& ego, const std::vector<RadarPoint>& points,
                 const TemperatureImage& thermal, const LabelImage* labels, const Rgb8Image& camera);

  // Closes the bag and renames it into place.
  void finish();

  // The stamp of scene time `time_s`.
  rosbag_io::StampNs stamp_of(double time_s) const;

 private:
  SimulationBagOptions options_;
  SensorCalibration calibration_;
  rosbag_io::BagWriter writer_;
  std::optional<rosbag_io::StampNs> last_stamp_;
};

}  // namespace radar4d::app
