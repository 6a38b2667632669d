// ROS 1 bags, written and read with the real rosbag library (rosbag::Bag, rosbag::View), behind
// plain data: the one place of the product that includes ROS headers (tests/check_architecture.sh
// holds it to that). The messages are the four a radar-thermal rig records:
// sensor_msgs/PointCloud2, sensor_msgs/Image, sensor_msgs/CameraInfo and tf2_msgs/TFMessage
// (/tf and /tf_static). What goes into them (topics, frame ids, fields) is decided by the callers
// (app/simulation_bag.hpp writes, app/bag_extraction.hpp reads).
//
// This header stays C++17 and free of ROS types: rosbag_io.cpp is compiled as C++17 in a target
// of its own, because ROS 1's generated message headers use std::allocator<void>::rebind, which
// C++20 removed.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace radar4d::app::rosbag_io {

// A ROS time as nanoseconds since the epoch: sec · 10⁹ + nsec (ROS 1 seconds are 32-bit).
using StampNs = std::uint64_t;
inline constexpr StampNs kNanosecondsPerSecond = 1'000'000'000ULL;
// The largest stamp ROS 1 can hold (2³² − 1 s and 999999999 ns).
inline constexpr StampNs kLatestStampNs = 4294967295ULL * kNanosecondsPerSecond + 999'999'999ULL;

// "sec.nsec" with nine nanosecond digits, as ros::Time prints it (1700000000.100000000).
std::string stamp_text(StampNs stamp);

// sensor_msgs/PointField datatypes.
enum class PointFieldType : std::uint8_t {
  kInt8 = 1,
  kUint8 = 2,
  kInt16 = 3,
  kUint16 = 4,
  kInt32 = 5,
  kUint32 = 6,
  kFloat32 = 7,
  kFloat64 = 8,
};

struct PointFieldSpec {
  std::string name;
  std::uint32_t offset_bytes = 0;
  std::uint8_t datatype = 0;  // PointFieldType as recorded (unchecked: readers check it)
  std::uint32_t count = 1;
};

struct PointCloudMessage {
  StampNs stamp_ns = 0;
  std::string frame_id;
  std::uint32_t height = 1;
  std::uint32_t width = 0;
  std::vector<PointFieldSpec> fields;
  bool is_bigendian = false;
  std::uint32_t point_step_bytes = 0;
  std::uint32_t row_step_bytes = 0;
  std::vector<std::uint8_t> data;
  bool is_dense = true;
};

struct ImageMessage {
  StampNs stamp_ns = 0;
  std::string frame_id;
  std::uint32_t height_px = 0;
  std::uint32_t width_px = 0;
  std::string encoding;  // sensor_msgs/image_encodings: "mono16", "rgb8", ...
  bool is_bigendian = false;
  std::uint32_t step_bytes = 0;  // bytes per row
  std::vector<std::uint8_t> data;
};

struct CameraInfoMessage {
  StampNs stamp_ns = 0;
  std::string frame_id;
  std::uint32_t height_px = 0;
  std::uint32_t width_px = 0;
  std::string distortion_model;
  std::vector<double> d;
  std::array<double, 9> k{};   // row-major 3 × 3 intrinsics
  std::array<double, 9> r{};   // rectification rotation
  std::array<double, 12> p{};  // row-major 3 × 4 projection
};

// One geometry_msgs/TransformStamped: parent_from_child, so a child-frame point p maps to
// rotation · p + translation in the parent frame (tf's convention).
struct TransformMessage {
  StampNs stamp_ns = 0;
  std::string parent_frame_id;
  std::string child_frame_id;
  std::array<double, 3> translation_m{};
  std::array<double, 4> rotation_xyzw{0, 0, 0, 1};
};

enum class Compression { kNone, kLz4, kBz2 };

// A bag written under a temporary name beside the target (core/atomic_file.hpp) and renamed
// into place by commit(); destroyed uncommitted (an error, a kill that unwinds), it removes the
// temporary, so no half-written bag ever carries the final name.
class BagWriter {
 public:
  // UsageError when the temporary cannot be created.
  BagWriter(const std::filesystem::path& file, Compression compression);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // Each message is recorded at its header stamp (the bag's record time is the stamp, as
  // `rosbag record` of a simulation clock would give).
  void write(const std::string& topic, const PointCloudMessage& cloud);
  void write(const std::string& topic, const ImageMessage& image);
  void write(const std::string& topic, const CameraInfoMessage& info);
  // One tf2_msgs/TFMessage recorded at `stamp`. `latched` marks the connection latching, as
  // tf2_ros' static broadcaster publishes /tf_static (players then deliver it to late joiners).
  void write(const std::string& topic, StampNs stamp, const std::vector<TransformMessage>& transforms, bool latched);

  // Closes the bag (writing its index) and renames it into place; std::runtime_error naming the
  // file when either fails.
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct TopicSummary {
  std::string topic;
  std::string datatype;  // "sensor_msgs/PointCloud2"
  std::uint64_t messages = 0;
};

// A bag opened for reading. Every failure of the library (not a bag, truncated, unindexed, a
// message that does not deserialize, a topic of another type than asked) is an InputError naming
// the file (and the topic where there is one).
class BagReader {
 public:
  explicit BagReader(const std::filesystem::path& file);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const std::filesystem::path& file() const;
  // Sorted by topic name.
  const std::vector<TopicSummary>& topics() const;
  // nullptr when the bag has no such topic.
  const TopicSummary* find_topic(const std::string& topic) const;

  // Every message of `topic`, in the bag's time order.
  void read_point_clouds(const std::string& topic, const std::function<void(const PointCloudMessage&)>& visit) const;
  void read_images(const std::string& topic, const std::function<void(const ImageMessage&)>& visit) const;
  void read_camera_infos(const std::string& topic, const std::function<void(const CameraInfoMessage&)>& visit) const;
  // Every transform of every tf2_msgs/TFMessage on `topic`.
  void read_transforms(const std::string& topic, const std::function<void(const TransformMessage&)>& visit) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace radar4d::app::rosbag_io
