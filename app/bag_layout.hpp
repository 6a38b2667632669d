// The ROS 1 bag layout radar4d records (`simulate --rosbag`) and reads by default (`extract`,
// `project BAG`): topic names, frame ids and the radar cloud's fields, written once so writer and
// reader agree (README.md, "ROS bags").
#pragma once

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "app/rosbag_io.hpp"
#include "core/error.hpp"

namespace radar4d::app {

// Topic names; each image topic has its sensor_msgs/CameraInfo beside it
// (camera_info_topic_for), as image_transport's camera publishers name them.
struct BagTopics {
  std::string radar = "/radar/points";         // sensor_msgs/PointCloud2
  std::string thermal = "/thermal/image_raw";  // sensor_msgs/Image, mono16, 0.01 K per count
  std::string labels = "/thermal/labels";      // sensor_msgs/Image, mono16 person ids (ground truth)
  std::string camera = "/camera/image_raw";    // sensor_msgs/Image, rgb8
};
inline constexpr const char* kTfTopic = "/tf";
inline constexpr const char* kTfStaticTopic = "/tf_static";

// Frame ids (REP 103 axes; REP 105 names). odom is the scene's world frame: the simulated ego
// motion is exact and continuous, which is what REP 105 asks of odom.
inline constexpr const char* kOdomFrame = "odom";
inline constexpr const char* kBodyFrame = "base_link";
inline constexpr const char* kRadarFrame = "radar";
inline constexpr const char* kThermalMountFrame = "thermal_link";
inline constexpr const char* kThermalOpticalFrame = "thermal_optical_frame";  // z forward, x right, y down
inline constexpr const char* kCameraMountFrame = "camera_link";
inline constexpr const char* kCameraOpticalFrame = "camera_optical_frame";

// The stamp of scene time 0 unless --rosbag-start-time says otherwise: fixed, so the same run
// gives the same bag bytes (2023-11-14 22:13:20 UTC; ROS 1 bags cannot hold time 0).
inline constexpr rosbag_io::StampNs kDefaultBagStartNs = 1'700'000'000ULL * rosbag_io::kNanosecondsPerSecond;

// "<namespace of the image topic>/camera_info": /thermal/image_raw → /thermal/camera_info.
inline std::string camera_info_topic_for(const std::string& image_topic) {
  const auto slash = image_topic.rfind('/');
  return (slash == std::string::npos ? std::string() : image_topic.substr(0, slash)) + "/camera_info";
}

// A graph resource name as ROS 1 allows it: a letter, '/' or '~' first, then letters, digits, '_'
// and '/'. UsageError naming the option otherwise.
inline void check_topic_name(std::string_view option, const std::string& topic) {
  bool ok = !topic.empty() && (std::isalpha(static_cast<unsigned char>(topic[0])) || topic[0] == '/' || topic[0] == '~');
  for (char c : topic) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '~');
  ok = ok && topic.find("//") == std::string::npos && topic.back() != '/';
  if (!ok) throw UsageError(std::string(option) + ": '" + topic + "' is not a ROS topic name");
}

// The file stem of a recorded frame: its stamp as "sec.nsec" (as ros::Time prints it and
// pcl_ros' bag_to_pcd names its files), the seconds zero-padded to ten digits so file-name
// order is time order even for stamps before 2001.
inline std::string stamp_file_stem(rosbag_io::StampNs stamp) {
  char text[32];
  std::snprintf(text, sizeof text, "%010llu.%09llu",
                static_cast<unsigned long long>(stamp / rosbag_io::kNanosecondsPerSecond),
                static_cast<unsigned long long>(stamp % rosbag_io::kNanosecondsPerSecond));
  return text;
}

// "SEC[.FRACTION]" (up to nine fraction digits) as nanoseconds, exactly (a double would lose
// the nanoseconds of today's epoch seconds); UsageError naming the option when it is not one, is
// zero or is beyond what ROS 1 holds.
inline rosbag_io::StampNs parse_stamp(std::string_view option, const std::string& text) {
  const auto dot = text.find('.');
  const std::string seconds = text.substr(0, dot);
  const std::string fraction = dot == std::string::npos ? "" : text.substr(dot + 1);
  auto digits = [](const std::string& s) {
    for (char c : s) {
      if (c < '0' || c > '9') return false;
    }
    return true;
  };
  if (seconds.empty() || seconds.size() > 10 || fraction.size() > 9 || !digits(seconds) || !digits(fraction) ||
      (dot != std::string::npos && fraction.empty())) {
    throw UsageError(std::string(option) + ": expected seconds since the epoch, SEC[.FRACTION], got '" + text + "'");
  }
  std::uint64_t ns = std::stoull(seconds) * rosbag_io::kNanosecondsPerSecond;
  std::uint64_t scale = rosbag_io::kNanosecondsPerSecond;
  for (char c : fraction) {
    scale /= 10;
    ns += static_cast<std::uint64_t>(c - '0') * scale;
  }
  if (ns == 0 || ns > rosbag_io::kLatestStampNs) {
    throw UsageError(std::string(option) + ": " + text + " is outside what a ROS 1 bag holds (above 0, below 2^32 s)");
  }
  return ns;
}

}  // namespace radar4d::app
