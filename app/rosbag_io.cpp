// Compiled as C++17 (app/CMakeLists.txt, target radar4d_rosbag_io): see rosbag_io.hpp.
#include "app/rosbag_io.hpp"

#include <console_bridge/console.h>
#include <geometry_msgs/TransformStamped.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <spdlog/spdlog.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <new>
#include <stdexcept>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace radar4d::app::rosbag_io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCallerId = "/radar4d";

// rosbag reports through console_bridge, which prints to stderr: its complaints about a bad bag
// would come on top of our one error line. They go to the debug log instead.
class ConsoleToLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) spdlog::debug("rosbag: {}", text);
  }
};

void route_rosbag_logging() {
  static ConsoleToLog handler;
  static const bool routed = [] {
    console_bridge::useOutputHandler(&handler);
    return true;
  }();
  (void)routed;
}

ros::Time to_ros_time(StampNs stamp) {
  ros::Time time;
  time.fromNSec(stamp);
  return time;
}

std_msgs::Header header_of(StampNs stamp, const std::string& frame_id) {
  std_msgs::Header header;
  header.stamp = to_ros_time(stamp);
  header.frame_id = frame_id;
  return header;
}

// The connection header a ROS publisher gives: with it the bag records who published and
// whether the topic is latched, as `rosbag record` does.
template <class Message>
boost::shared_ptr<ros::M_string> connection_header(const Message& message, bool latched) {
  auto header = boost::make_shared<ros::M_string>();
  (*header)["type"] = ros::message_traits::datatype(message);
  (*header)["md5sum"] = ros::message_traits::md5sum(message);
  (*header)["message_definition"] = ros::message_traits::definition(message);
  (*header)["callerid"] = kCallerId;
  (*header)["latching"] = latched ? "1" : "0";
  return header;
}

}  // namespace

std::string stamp_text(StampNs stamp) {
  char text[32];
  std::snprintf(text, sizeof text, "%llu.%09llu", static_cast<unsigned long long>(stamp / kNanosecondsPerSecond),
                static_cast<unsigned long long>(stamp % kNanosecondsPerSecond));
  return text;
}

// ------------------------------------------------------------------------------------- writer

struct BagWriter::Impl {
  fs::path target;
  fs::path temporary;
  rosbag::Bag bag;
  bool open = false;
  bool committed = false;

  template <class Message>
  void write(const std::string& topic, StampNs stamp, const Message& message, bool latched) {
    if (stamp == 0 || stamp > kLatestStampNs) {
      throw std::logic_error("stamp " + std::to_string(stamp) + " ns is outside what a ROS 1 bag holds");
    }
    try {
      bag.write(topic, to_ros_time(stamp), message, connection_header(message, latched));
    } catch (const ros::Exception& e) {
      throw std::runtime_error("cannot write " + target.string() + ": " + e.what());
    }
  }
};

BagWriter::BagWriter(const fs::path& file, Compression compression) : impl_(std::make_unique<Impl>()) {
  route_rosbag_logging();
  impl_->target = file;
  impl_->temporary = temporary_path_for(file);
  try {
    impl_->bag.open(impl_->temporary.string(), rosbag::bagmode::Write);
    impl_->open = true;
    switch (compression) {
      case Compression::kNone: impl_->bag.setCompression(rosbag::compression::Uncompressed); break;
      case Compression::kLz4: impl_->bag.setCompression(rosbag::compression::LZ4); break;
      case Compression::kBz2: impl_->bag.setCompression(rosbag::compression::BZ2); break;
    }
  } catch (const ros::Exception& e) {
    std::error_code ec;
    fs::remove(impl_->temporary, ec);
    throw UsageError("cannot write " + file.string() + ": " + e.what());
  }
}

BagWriter::~BagWriter() {
  if (impl_->committed) return;
  try {
    if (impl_->open) impl_->bag.close();
  } catch (...) {
    // The temporary goes anyway.
  }
  std::error_code ec;
  fs::remove(impl_->temporary, ec);
}

void BagWriter::write(const std::string& topic, const PointCloudMessage& cloud) {
  sensor_msgs::PointCloud2 message;
  message.header = header_of(cloud.stamp_ns, cloud.frame_id);
  message.height = cloud.height;
  message.width = cloud.width;
  for (const PointFieldSpec& f : cloud.fields) {
    sensor_msgs::PointField field;
    field.name = f.name;
    field.offset = f.offset_bytes;
    field.datatype = f.datatype;
    field.count = f.count;
    message.fields.push_back(field);
  }
  message.is_bigendian = cloud.is_bigendian;
  message.point_step = cloud.point_step_bytes;
  message.row_step = cloud.row_step_bytes;
  message.data = cloud.data;
  message.is_dense = cloud.is_dense;
  impl_->write(topic, cloud.stamp_ns, message, false);
}

void BagWriter::write(const std::string& topic, const ImageMessage& image) {
  sensor_msgs::Image message;
  message.header = header_of(image.stamp_ns, image.frame_id);
  message.height = image.height_px;
  message.width = image.width_px;
  message.encoding = image.encoding;
  message.is_bigendian = image.is_bigendian;
  message.step = image.step_bytes;
  message.data = image.data;
  impl_->write(topic, image.stamp_ns, message, false);
}

void BagWriter::write(const std::string& topic, const CameraInfoMessage& info) {
  sensor_msgs::CameraInfo message;
  message.header = header_of(info.stamp_ns, info.frame_id);
  message.height = info.height_px;
  message.width = info.width_px;
  message.distortion_model = info.distortion_model;
  message.D = info.d;
  std::copy(info.k.begin(), info.k.end(), message.K.begin());
  std::copy(info.r.begin(), info.r.end(), message.R.begin());
  std::copy(info.p.begin(), info.p.end(), message.P.begin());
  impl_->write(topic, info.stamp_ns, message, false);
}

void BagWriter::write(const std::string& topic, StampNs stamp, const std::vector<TransformMessage>& transforms,
                      bool latched) {
  tf2_msgs::TFMessage message;
  for (const TransformMessage& t : transforms) {
    geometry_msgs::TransformStamped stamped;
    stamped.header = header_of(t.stamp_ns, t.parent_frame_id);
    stamped.child_frame_id = t.child_frame_id;
    stamped.transform.translation.x = t.translation_m[0];
    stamped.transform.translation.y = t.translation_m[1];
    stamped.transform.translation.z = t.translation_m[2];
    stamped.transform.rotation.x = t.rotation_xyzw[0];
    stamped.transform.rotation.y = t.rotation_xyzw[1];
    stamped.transform.rotation.z = t.rotation_xyzw[2];
    stamped.transform.rotation.w = t.rotation_xyzw[3];
    message.transforms.push_back(stamped);
  }
  impl_->write(topic, stamp, message, latched);
}

void BagWriter::commit() {
  try {
    impl_->bag.close();
    impl_->open = false;
  } catch (const ros::Exception& e) {
    throw std::runtime_error("cannot write " + impl_->target.string() + ": " + e.what());
  }
  commit_temporary(impl_->temporary, impl_->target);
  impl_->committed = true;
}

// ------------------------------------------------------------------------------------- reader

struct BagReader::Impl {
  fs::path file;
  rosbag::Bag bag;
  std::vector<TopicSummary> topics;

  InputError error(const std::string& topic, const std::string& what) const {
    return InputError(file.string(), 0, (topic.empty() ? "" : topic + ": ") + what);
  }

  // The topic exists and carries `datatype`; InputError listing what the bag has otherwise.
  void require(const std::string& topic, const std::string& datatype) const {
    const auto it = std::find_if(topics.begin(), topics.end(), [&](const TopicSummary& t) { return t.topic == topic; });
    if (it == topics.end()) {
      std::string listed;
      for (const TopicSummary& t : topics) listed += (listed.empty() ? "" : ", ") + t.topic + " (" + t.datatype + ")";
      throw error("", "has no topic " + topic + (listed.empty() ? " (it holds no messages)" : "; it has " + listed));
    }
    if (it->datatype != datatype) throw error(topic, "is a " + it->datatype + " topic, expected " + datatype);
  }

  // Each message of `topic` deserialized as Message, handed to `visit`. Failures of the library
  // become InputErrors naming the bag; what `visit` throws passes through unchanged.
  template <class Message, class Visit>
  void read(const std::string& topic, const Visit& visit) const {
    require(topic, ros::message_traits::datatype<Message>());
    std::size_t index = 0;
    try {
      rosbag::View view(bag, rosbag::TopicQuery(topic));
      for (const rosbag::MessageInstance& m : view) {
        const boost::shared_ptr<Message> message = m.instantiate<Message>();
        if (!message) {
          throw error(topic, "message " + std::to_string(index) + " is a " + m.getDataType() + " with md5sum " +
                                 m.getMD5Sum() + ", not the " + ros::message_traits::datatype<Message>() + " this tool reads");
        }
        visit(*message);
        ++index;
      }
    } catch (const ros::Exception& e) {
      throw error(topic, "message " + std::to_string(index) + " cannot be read (" + e.what() + "): the bag is corrupt");
    } catch (const std::bad_alloc&) {
      throw error(topic, "message " + std::to_string(index) + " claims more data than memory holds: the bag is corrupt");
    } catch (const std::length_error&) {
      throw error(topic, "message " + std::to_string(index) + " claims more data than memory holds: the bag is corrupt");
    }
  }
};

BagReader::BagReader(const fs::path& file) : impl_(std::make_unique<Impl>()) {
  route_rosbag_logging();
  impl_->file = file;
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file.string(), 0, "is a folder, expected a ROS 1 bag (.bag)");
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string(), 0, "no such file");
  try {
    impl_->bag.open(file.string(), rosbag::bagmode::Read);
    rosbag::View all(impl_->bag);
    std::map<std::string, TopicSummary> by_topic;
    for (const rosbag::ConnectionInfo* connection : all.getConnections()) {
      TopicSummary& summary = by_topic[connection->topic];
      summary.topic = connection->topic;
      summary.datatype = connection->datatype;
    }
    for (auto& [topic, summary] : by_topic) {
      rosbag::View one(impl_->bag, rosbag::TopicQuery(topic));
      summary.messages = one.size();
      impl_->topics.push_back(summary);
    }
  } catch (const rosbag::BagUnindexedException&) {
    throw InputError(file.string(), 0,
                     "the bag has no index: it is truncated or its recording was cut off (`rosbag reindex` may "
                     "recover what was written)");
  } catch (const ros::Exception& e) {
    throw InputError(file.string(), 0, std::string("cannot be read as a ROS 1 bag, it is truncated or corrupt (") + e.what() + ")");
  } catch (const std::bad_alloc&) {
    throw InputError(file.string(), 0, "cannot be read as a ROS 1 bag, it is corrupt (a record claims more data than memory holds)");
  } catch (const std::length_error&) {
    throw InputError(file.string(), 0, "cannot be read as a ROS 1 bag, it is corrupt (a record claims more data than memory holds)");
  }
}

BagReader::~BagReader() = default;

const fs::path& BagReader::file() const { return impl_->file; }

const std::vector<TopicSummary>& BagReader::topics() const { return impl_->topics; }

const TopicSummary* BagReader::find_topic(const std::string& topic) const {
  for (const TopicSummary& t : impl_->topics) {
    if (t.topic == topic) return &t;
  }
  return nullptr;
}

void BagReader::read_point_clouds(const std::string& topic, const std::function<void(const PointCloudMessage&)>& visit) const {
  impl_->read<sensor_msgs::PointCloud2>(topic, [&](const sensor_msgs::PointCloud2& message) {
    PointCloudMessage cloud;
    cloud.stamp_ns = message.header.stamp.toNSec();
    cloud.frame_id = message.header.frame_id;
    cloud.height = message.height;
    cloud.width = message.width;
    for (const sensor_msgs::PointField& f : message.fields) {
      cloud.fields.push_back({f.name, f.offset, f.datatype, f.count});
    }
    cloud.is_bigendian = message.is_bigendian != 0;
    cloud.point_step_bytes = message.point_step;
    cloud.row_step_bytes = message.row_step;
    cloud.data.assign(message.data.begin(), message.data.end());
    cloud.is_dense = message.is_dense != 0;
    visit(cloud);
  });
}

void BagReader::read_images(const std::string& topic, const std::function<void(const ImageMessage&)>& visit) const {
  impl_->read<sensor_msgs::Image>(topic, [&](const sensor_msgs::Image& message) {
    ImageMessage image;
    image.stamp_ns = message.header.stamp.toNSec();
    image.frame_id = message.header.frame_id;
    image.height_px = message.height;
    image.width_px = message.width;
    image.encoding = message.encoding;
    image.is_bigendian = message.is_bigendian != 0;
    image.step_bytes = message.step;
    image.data.assign(message.data.begin(), message.data.end());
    visit(image);
  });
}

void BagReader::read_camera_infos(const std::string& topic,
                                  const std::function<void(const CameraInfoMessage&)>& visit) const {
  impl_->read<sensor_msgs::CameraInfo>(topic, [&](const sensor_msgs::CameraInfo& message) {
    CameraInfoMessage info;
    info.stamp_ns = message.header.stamp.toNSec();
    info.frame_id = message.header.frame_id;
    info.height_px = message.height;
    info.width_px = message.width;
    info.distortion_model = message.distortion_model;
    info.d.assign(message.D.begin(), message.D.end());
    std::copy(message.K.begin(), message.K.end(), info.k.begin());
    std::copy(message.R.begin(), message.R.end(), info.r.begin());
    std::copy(message.P.begin(), message.P.end(), info.p.begin());
    visit(info);
  });
}

void BagReader::read_transforms(const std::string& topic, const std::function<void(const TransformMessage&)>& visit) const {
  impl_->read<tf2_msgs::TFMessage>(topic, [&](const tf2_msgs::TFMessage& message) {
    for (const geometry_msgs::TransformStamped& stamped : message.transforms) {
      TransformMessage t;
      t.stamp_ns = stamped.header.stamp.toNSec();
      t.parent_frame_id = stamped.header.frame_id;
      t.child_frame_id = stamped.child_frame_id;
      t.translation_m = {stamped.transform.translation.x, stamped.transform.translation.y, stamped.transform.translation.z};
      t.rotation_xyzw = {stamped.transform.rotation.x, stamped.transform.rotation.y, stamped.transform.rotation.z,
                         stamped.transform.rotation.w};
      visit(t);
    }
  });
}

}  // namespace radar4d::app::rosbag_io
