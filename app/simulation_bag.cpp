#include "app/simulation_bag.hpp"

#include <CLI/CLI.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

#include "infer/io/image_png.hpp"

namespace radar4d::app {
namespace {

using rosbag_io::PointFieldType;
using rosbag_io::StampNs;

rosbag_io::TransformMessage transform(StampNs stamp, const char* parent, const char* child,
                                      const Eigen::Isometry3d& parent_from_child) {
  rosbag_io::TransformMessage t;
  t.stamp_ns = stamp;
  t.parent_frame_id = parent;
  t.child_frame_id = child;
  const Eigen::Vector3d p = parent_from_child.translation();
  t.translation_m = {p.x(), p.y(), p.z()};
  Eigen::Quaterniond q = Eigen::Quaterniond(parent_from_child.linear()).normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // the same rotation; w ≥ 0 reads more easily
  t.rotation_xyzw = {q.x(), q.y(), q.z(), q.w()};
  return t;
}

// The camera's mount frame (REP 103 axes) to its optical frame (z forward, x right, y down).
Eigen::Isometry3d mount_from_optical() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = optical_from_body_axes().transpose();
  return t;
}

rosbag_io::CameraInfoMessage camera_info(StampNs stamp, const char* frame, const PinholeIntrinsics& k) {
  rosbag_io::CameraInfoMessage info;
  info.stamp_ns = stamp;
  info.frame_id = frame;
  info.width_px = static_cast<std::uint32_t>(k.width_px);
  info.height_px = static_cast<std::uint32_t>(k.height_px);
  // The simulated cameras are ideal pinholes; ROS's convention (OpenCV's: pixel centres at
  // integer coordinates) is ours, so K carries over as it is.
  info.distortion_model = "plumb_bob";
  info.d = {0, 0, 0, 0, 0};
  info.k = {k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1};
  info.r = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.p = {k.fx_px, 0, k.cx_px, 0, 0, k.fy_px, k.cy_px, 0, 0, 0, 1, 0};
  return info;
}

rosbag_io::ImageMessage mono16_image(StampNs stamp, const char* frame, int width_px, int height_px,
                                     const std::vector<std::uint16_t>& samples) {
  rosbag_io::ImageMessage image;
  image.stamp_ns = stamp;
  image.frame_id = frame;
  image.width_px = static_cast<std::uint32_t>(width_px);
  image.height_px = static_cast<std::uint32_t>(height_px);
  image.encoding = "mono16";
  image.is_bigendian = false;
  image.step_bytes = 2 * image.width_px;
  image.data.resize(2 * samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {  // little-endian whatever the host
    image.data[2 * i] = static_cast<std::uint8_t>(samples[i] & 0xff);
    image.data[2 * i + 1] = static_cast<std::uint8_t>(samples[i] >> 8);
  }
  return image;
}

rosbag_io::Compression compression_from(const std::string& name) {
  if (name == "none") return rosbag_io::Compression::kNone;
  if (name == "lz4") return rosbag_io::Compression::kLz4;
  if (name == "bz2") return rosbag_io::Compression::kBz2;
  throw UsageError("--rosbag-compression: expected none, lz4 or bz2, got '" + name + "'");
}

template <class T>
void put(std::vector<std::uint8_t>& data, std::size_t offset, T value) {
  std::memcpy(data.data() + offset, &value, sizeof value);
}

}  // namespace

void add_rosbag_options(CLI::App& command, RosbagCommandLine& options) {
  command.add_option("--rosbag", options.file, "Also record the run as a ROS 1 bag (README.md, \"ROS bags\")");
  command.add_option("--rosbag-start-time", options.start_time,
                     "Stamp of scene time 0, seconds since the epoch SEC[.FRACTION] (default: 1700000000, fixed so "
                     "bags are reproducible)");
  command.add_option("--rosbag-compression", options.compression, "Bag chunk compression: none, lz4 or bz2")
      ->capture_default_str();
  command.add_option("--radar-topic", options.topics.radar, "Bag topic of the radar point clouds")->capture_default_str();
  command.add_option("--thermal-topic", options.topics.thermal, "Bag topic of the thermal images (camera_info beside it)")
      ->capture_default_str();
  command.add_option("--labels-topic", options.topics.labels, "Bag topic of the ground-truth person-id images ('' for none)")
      ->capture_default_str();
  command.add_option("--camera-topic", options.topics.camera, "Bag topic of the color images (camera_info beside it)")
      ->capture_default_str();
}

std::optional<SimulationBagOptions> rosbag_options_from(const RosbagCommandLine& options) {
  SimulationBagOptions bag;
  const bool wanted = !options.file.empty();
  if (!wanted) {
    if (!options.start_time.empty()) throw UsageError("--rosbag-start-time needs --rosbag FILE");
    return std::nullopt;
  }
  bag.file = options.file;
  if (!options.start_time.empty()) bag.start_ns = parse_stamp("--rosbag-start-time", options.start_time);
  bag.compression = compression_from(options.compression);
  bag.topics = options.topics;
  check_topic_name("--radar-topic", bag.topics.radar);
  check_topic_name("--thermal-topic", bag.topics.thermal);
  check_topic_name("--camera-topic", bag.topics.camera);
  if (!bag.topics.labels.empty()) check_topic_name("--labels-topic", bag.topics.labels);
  const std::vector<std::string> topics = {bag.topics.radar,
                                           bag.topics.thermal,
                                           camera_info_topic_for(bag.topics.thermal),
                                           bag.topics.camera,
                                           camera_info_topic_for(bag.topics.camera),
                                           bag.topics.labels,
                                           kTfTopic,
                                           kTfStaticTopic};
  std::set<std::string> seen;
  for (const std::string& topic : topics) {
    if (topic.empty()) continue;
    if (!seen.insert(topic).second) {
      throw UsageError("--rosbag: two streams would share the topic " + topic +
                       " (camera_info goes beside each image topic, so the thermal and camera topics need namespaces "
                       "of their own)");
    }
  }
  return bag;
}

rosbag_io::PointCloudMessage radar_cloud_message(const std::vector<RadarPoint>& points, StampNs stamp) {
  rosbag_io::PointCloudMessage cloud;
  cloud.stamp_ns = stamp;
  cloud.frame_id = kRadarFrame;
  // The Sensrad driver's fields in its order, then ours.
  const char* floats[] = {"x", "y", "z", "range", "elevation", "azimuth", "power", "doppler", "rcs"};
  std::uint32_t offset = 0;
  for (const char* name : floats) {
    cloud.fields.push_back({name, offset, static_cast<std::uint8_t>(PointFieldType::kFloat32), 1});
    offset += 4;
  }
  for (const char* name : {"label", "instance"}) {
    cloud.fields.push_back({name, offset, static_cast<std::uint8_t>(PointFieldType::kUint16), 1});
    offset += 2;
  }
  cloud.point_step_bytes = offset;
  cloud.height = 1;
  cloud.width = static_cast<std::uint32_t>(points.size());
  cloud.row_step_bytes = cloud.point_step_bytes * cloud.width;
  cloud.is_bigendian = false;
  cloud.is_dense = true;  // no NaN points: every return is a detection
  static_assert(std::endian::native == std::endian::little, "PointCloud2 data is written little-endian by memcpy");
  cloud.data.resize(static_cast<std::size_t>(cloud.row_step_bytes));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RadarPoint& p = points[i];
    const std::size_t at = i * cloud.point_step_bytes;
    const float values[] = {p.x_m, p.y_m, p.z_m, p.range_m, p.elevation_rad, p.azimuth_rad, p.power_db, p.doppler_mps, p.rcs_dbsm};
    for (std::size_t f = 0; f < 9; ++f) put(cloud.data, at + 4 * f, values[f]);
    put(cloud.data, at + 36, p.label);
    put(cloud.data, at + 38, p.instance);
  }
  return cloud;
}

SimulationBag::SimulationBag(const SimulationBagOptions& options, const SensorCalibration& calibration)
    : options_(options), calibration_(calibration), writer_(options.file, options.compression) {
  const StampNs start = options_.start_ns;
  const std::vector<rosbag_io::TransformMessage> rig = {
      transform(start, kBodyFrame, kRadarFrame, calibration_.body_from_radar),
      transform(start, kBodyFrame, kThermalMountFrame, calibration_.thermal.body_from_mount),
      transform(start, kThermalMountFrame, kThermalOpticalFrame, mount_from_optical()),
      transform(start, kBodyFrame, kCameraMountFrame, calibration_.camera.body_from_mount),
      transform(start, kCameraMountFrame, kCameraOpticalFrame, mount_from_optical()),
  };
  writer_.write(kTfStaticTopic, start, rig, true);
}

StampNs SimulationBag::stamp_of(double time_s) const {
  if (!(time_s >= 0) || !std::isfinite(time_s)) throw std::logic_error("scene time " + std::to_string(time_s) + " s");
  const double offset_ns = std::round(time_s * 1e9);
  const StampNs stamp = options_.start_ns + static_cast<StampNs>(offset_ns);
  if (offset_ns > static_cast<double>(rosbag_io::kLatestStampNs) || stamp > rosbag_io::kLatestStampNs) {
    throw UsageError("--rosbag-start-time: scene time " + std::to_string(time_s) +
                     " s after it is beyond what a ROS 1 bag holds (2^32 s)");
  }
  return stamp;
}

void SimulationBag::add_frame(double time_s, const EgoState& ego, const std::vector<RadarPoint>& points,
                              const TemperatureImage& thermal, const LabelImage* labels, const Rgb8Image& camera) {
  const StampNs stamp = stamp_of(time_s);
  if (last_stamp_ && stamp <= *last_stamp_) {
    throw std::logic_error("frame stamps must increase: " + rosbag_io::stamp_text(stamp) + " after " +
                           rosbag_io::stamp_text(*last_stamp_));
  }
  last_stamp_ = stamp;
  const BagTopics& topics = options_.topics;
  writer_.write(kTfTopic, stamp, {transform(stamp, kOdomFrame, kBodyFrame, ego.world_from_body)}, false);
  writer_.write(topics.radar, radar_cloud_message(points, stamp));

  writer_.write(camera_info_topic_for(topics.thermal), camera_info(stamp, kThermalOpticalFrame, calibration_.thermal.intrinsics));
  writer_.write(topics.thermal, mono16_image(stamp, kThermalOpticalFrame, thermal.width_px, thermal.height_px,
                                             infer::temperature_counts(thermal)));
  if (!topics.labels.empty()) {
    if (labels == nullptr) throw std::logic_error("a labels topic but no label image");
    writer_.write(topics.labels, mono16_image(stamp, kThermalOpticalFrame, labels->width_px, labels->height_px, labels->ids));
  }

  writer_.write(camera_info_topic_for(topics.camera), camera_info(stamp, kCameraOpticalFrame, calibration_.camera.intrinsics));
  rosbag_io::ImageMessage color;
  color.stamp_ns = stamp;
  color.frame_id = kCameraOpticalFrame;
  color.width_px = static_cast<std::uint32_t>(camera.width_px);
  color.height_px = static_cast<std::uint32_t>(camera.height_px);
  color.encoding = "rgb8";
  color.step_bytes = 3 * color.width_px;
  color.data = camera.rgb;
  writer_.write(topics.camera, color);
}

void SimulationBag::finish() { writer_.commit(); }

}  // namespace radar4d::app
