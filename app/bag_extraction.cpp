#include "app/bag_extraction.hpp"

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <system_error>

#include "app/rosbag_io.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "infer/io/calibration_file.hpp"
#include "infer/io/image_png.hpp"
#include "infer/io/label_png.hpp"
#include "infer/io/png_codec.hpp"
#include "infer/io/radar_pcd.hpp"
#include "infer/io/recorded_pcd.hpp"

namespace radar4d::app {
namespace {

namespace fs = std::filesystem;
using rosbag_io::StampNs;

// ------------------------------------------------------------------------------- point clouds

struct FieldReader {
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
};

std::uint32_t field_size_bytes(std::uint8_t datatype) {
  switch (datatype) {
    case 1: case 2: return 1;
    case 3: case 4: return 2;
    case 5: case 6: case 7: return 4;
    case 8: return 8;
    default: return 0;
  }
}

// One value of a field as double (every PointField type fits exactly), in the cloud's byte order.
double field_value(const std::uint8_t* at, std::uint8_t datatype, bool big_endian) {
  std::uint8_t bytes[8];
  const std::uint32_t size = field_size_bytes(datatype);
  for (std::uint32_t i = 0; i < size; ++i) bytes[i] = at[big_endian ? size - 1 - i : i];
  auto as = [&](auto value) {
    std::memcpy(&value, bytes, sizeof value);
    return static_cast<double>(value);
  };
  switch (datatype) {
    case 1: return as(std::int8_t{});
    case 2: return as(std::uint8_t{});
    case 3: return as(std::int16_t{});
    case 4: return as(std::uint16_t{});
    case 5: return as(std::int32_t{});
    case 6: return as(std::uint32_t{});
    case 7: return as(float{});
    default: return as(double{});
  }
}

// The radar cloud's points as this tool holds them, and which of its fields it had.
struct CloudPoints {
  std::vector<RadarPoint> points;
  bool has_rcs = false;
  std::vector<std::string> missing;  // of power, doppler (read as 0)
};

// Field names this tool reads: the Sensrad driver's and its own.
constexpr const char* kKnownFields[] = {"x", "y", "z", "range", "elevation", "azimuth", "power", "doppler",
                                        "rcs", "label", "instance"};

CloudPoints cloud_points(const rosbag_io::PointCloudMessage& cloud, const std::function<InputError(std::string)>& fail) {
  std::map<std::string, FieldReader> fields;
  std::string listed;
  for (const rosbag_io::PointFieldSpec& f : cloud.fields) {
    listed += (listed.empty() ? "" : " ") + f.name;
    if (std::find(std::begin(kKnownFields), std::end(kKnownFields), f.name) == std::end(kKnownFields)) continue;
    const std::uint32_t size = field_size_bytes(f.datatype);
    if (size == 0) throw fail("field " + f.name + " has the unknown PointField datatype " + std::to_string(f.datatype));
    if (f.count < 1) throw fail("field " + f.name + " has count 0");
    if (static_cast<std::uint64_t>(f.offset_bytes) + size > cloud.point_step_bytes) {
      throw fail("field " + f.name + " (offset " + std::to_string(f.offset_bytes) + ", " + std::to_string(size) +
                 " bytes) lies beyond the point step of " + std::to_string(cloud.point_step_bytes) + " bytes");
    }
    fields.emplace(f.name, FieldReader{f.offset_bytes, f.datatype});
  }
  std::string missing_xyz;
  for (const char* axis : {"x", "y", "z"}) {
    if (!fields.count(axis)) missing_xyz += (missing_xyz.empty() ? "" : ", ") + std::string(axis);
  }
  if (!missing_xyz.empty()) {
    throw fail("the point cloud has no " + missing_xyz + " field" + (missing_xyz.size() > 1 ? "s" : "") +
               " (its fields: " + (listed.empty() ? "none" : listed) + "); radar points need x, y and z");
  }
  const std::uint64_t points = static_cast<std::uint64_t>(cloud.width) * cloud.height;
  if (points > 0 && static_cast<std::uint64_t>(cloud.width) * cloud.point_step_bytes > cloud.row_step_bytes) {
    throw fail("row_step " + std::to_string(cloud.row_step_bytes) + " is less than width × point_step (" +
               std::to_string(cloud.width) + " × " + std::to_string(cloud.point_step_bytes) + ")");
  }
  if (static_cast<std::uint64_t>(cloud.row_step_bytes) * cloud.height != cloud.data.size()) {
    throw fail("holds " + std::to_string(cloud.data.size()) + " data bytes, but height × row_step is " +
               std::to_string(static_cast<std::uint64_t>(cloud.row_step_bytes) * cloud.height));
  }

  CloudPoints out;
  out.has_rcs = fields.count("rcs") > 0;
  for (const char* name : {"power", "doppler"}) {
    if (!fields.count(name)) out.missing.push_back(name);
  }
  out.points.reserve(points);
  auto value = [&](const std::uint8_t* point, const char* name, double fallback) {
    const auto it = fields.find(name);
    return it == fields.end() ? fallback : field_value(point + it->second.offset, it->second.datatype, cloud.is_bigendian);
  };
  for (std::uint32_t row = 0; row < cloud.height; ++row) {
    for (std::uint32_t column = 0; column < cloud.width; ++column) {
      const std::uint8_t* point =
          cloud.data.data() + static_cast<std::size_t>(row) * cloud.row_step_bytes + static_cast<std::size_t>(column) * cloud.point_step_bytes;
      const std::size_t index = static_cast<std::size_t>(row) * cloud.width + column;
      RadarPoint p;
      const double x = value(point, "x", 0), y = value(point, "y", 0), z = value(point, "z", 0);
      const double planar = std::hypot(x, y);
      const double range = value(point, "range", std::sqrt(planar * planar + z * z));
      const double azimuth = value(point, "azimuth", std::atan2(y, x));
      const double elevation = value(point, "elevation", std::atan2(z, planar));
      const double floats[] = {x, y, z, range, azimuth, elevation, value(point, "doppler", 0), value(point, "power", 0),
                               value(point, "rcs", 0)};
      const char* names[] = {"x", "y", "z", "range", "azimuth", "elevation", "doppler", "power", "rcs"};
      for (std::size_t i = 0; i < 9; ++i) {
        if (!std::isfinite(floats[i]) || std::abs(floats[i]) > 3.4028234663852886e38) {
          throw fail("point " + std::to_string(index) + " has " + names[i] + " = " + std::to_string(floats[i]) +
                     " (NaN or infinite values are not read)");
        }
      }
      p.x_m = static_cast<float>(x);
      p.y_m = static_cast<float>(y);
      p.z_m = static_cast<float>(z);
      p.range_m = static_cast<float>(range);
      p.azimuth_rad = static_cast<float>(azimuth);
      p.elevation_rad = static_cast<float>(elevation);
      p.doppler_mps = static_cast<float>(floats[6]);
      p.power_db = static_cast<float>(floats[7]);
      p.rcs_dbsm = static_cast<float>(floats[8]);
      for (const char* name : {"label", "instance"}) {
        const double v = value(point, name, 0);
        if (!(v >= 0 && v <= 65535 && v == std::floor(v))) {
          throw fail("point " + std::to_string(index) + " has " + name + " = " + std::to_string(v) +
                     " (expected an integer 0..65535)");
        }
        (std::strcmp(name, "label") == 0 ? p.label : p.instance) = static_cast<std::uint16_t>(v);
      }
      out.points.push_back(p);
    }
  }
  return out;
}

// ------------------------------------------------------------------------------------- images

enum class ImageKind { kThermal, kLabels, kCamera };

const char* kind_name(ImageKind kind) {
  switch (kind) {
    case ImageKind::kThermal: return "thermal";
    case ImageKind::kLabels: return "labels";
    default: return "camera";
  }
}

// Bytes per pixel of the encodings read for `kind`; 0 when it is not read.
std::uint32_t pixel_bytes(ImageKind kind, const std::string& encoding) {
  const bool mono16 = encoding == "mono16" || encoding == "16UC1";
  const bool mono8 = encoding == "mono8" || encoding == "8UC1";
  const bool color = encoding == "rgb8" || encoding == "bgr8";
  if (mono16) return kind == ImageKind::kCamera ? 0 : 2;
  if (mono8) return 1;
  if (color) return kind == ImageKind::kCamera || kind == ImageKind::kThermal ? 3 : 0;
  return 0;
}

std::string encodings_read(ImageKind kind) {
  switch (kind) {
    case ImageKind::kThermal: return "mono16, 16UC1, mono8, 8UC1, rgb8, bgr8";
    case ImageKind::kLabels: return "mono16, 16UC1, mono8, 8UC1";
    default: return "rgb8, bgr8, mono8, 8UC1";
  }
}

void check_image(ImageKind kind, const rosbag_io::ImageMessage& image, const std::function<InputError(std::string)>& fail) {
  const std::uint32_t bpp = pixel_bytes(kind, image.encoding);
  if (bpp == 0) {
    throw fail("encoding '" + image.encoding + "' is not read for " + kind_name(kind) + " images (expected " +
               encodings_read(kind) + ")");
  }
  if (image.width_px == 0 || image.height_px == 0) throw fail("the image is empty (" + std::to_string(image.width_px) + "x" + std::to_string(image.height_px) + ")");
  if (static_cast<std::uint64_t>(image.width_px) * bpp > image.step_bytes) {
    throw fail("step " + std::to_string(image.step_bytes) + " is less than width × " + std::to_string(bpp) + " bytes");
  }
  if (static_cast<std::uint64_t>(image.step_bytes) * image.height_px != image.data.size()) {
    throw fail("holds " + std::to_string(image.data.size()) + " data bytes, but height × step is " +
               std::to_string(static_cast<std::uint64_t>(image.step_bytes) * image.height_px));
  }
}

// The image as a PNG: 16-bit thermal samples in thermal.png's encoding (the counts as they are,
// so a bag of `simulate --rosbag` gives back its thermal.png bytes), labels as label images,
// everything else as 8-bit gray or RGB.
void write_image_png(ImageKind kind, const rosbag_io::ImageMessage& image, const fs::path& file) {
  const int width = static_cast<int>(image.width_px);
  const int height = static_cast<int>(image.height_px);
  const std::uint32_t bpp = pixel_bytes(kind, image.encoding);
  auto row = [&](std::uint32_t v) { return image.data.data() + static_cast<std::size_t>(v) * image.step_bytes; };
  if (bpp == 2) {
    std::vector<std::uint16_t> samples(static_cast<std::size_t>(width) * height);
    for (std::uint32_t v = 0; v < image.height_px; ++v) {
      const std::uint8_t* r = row(v);
      for (std::uint32_t u = 0; u < image.width_px; ++u) {
        const std::uint8_t lo = r[2 * u + (image.is_bigendian ? 1 : 0)];
        const std::uint8_t hi = r[2 * u + (image.is_bigendian ? 0 : 1)];
        samples[static_cast<std::size_t>(v) * width + u] = static_cast<std::uint16_t>(lo | (hi << 8));
      }
    }
    if (kind == ImageKind::kLabels) {
      LabelImage labels(width, height);
      labels.ids = std::move(samples);
      infer::write_label_png(file, labels);
    } else {
      infer::write_temperature_counts_png(file, width, height, samples);
    }
  } else if (bpp == 1) {
    std::vector<std::uint8_t> samples(static_cast<std::size_t>(width) * height);
    for (std::uint32_t v = 0; v < image.height_px; ++v) {
      std::memcpy(samples.data() + static_cast<std::size_t>(v) * width, row(v), image.width_px);
    }
    infer::write_gray8_png(file, width, height, samples);
  } else {
    Rgb8Image rgb(width, height);
    const bool bgr = image.encoding == "bgr8";
    for (std::uint32_t v = 0; v < image.height_px; ++v) {
      const std::uint8_t* r = row(v);
      for (std::uint32_t u = 0; u < image.width_px; ++u) {
        const std::uint8_t* px = r + 3 * u;
        rgb.set(static_cast<int>(u), static_cast<int>(v), bgr ? std::array<std::uint8_t, 3>{px[2], px[1], px[0]}
                                                               : std::array<std::uint8_t, 3>{px[0], px[1], px[2]});
      }
    }
    infer::write_rgb8_png(file, rgb);
  }
}

// For each cloud stamp the index (in bag order) of the image closest in time, none when the
// closest is further than max_offset; ties go to the earlier image.
std::vector<std::optional<std::size_t>> pair_closest(const std::vector<StampNs>& clouds, const std::vector<StampNs>& images,
                                                     StampNs max_offset_ns) {
  std::vector<std::size_t> order(images.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return images[a] < images[b]; });
  std::vector<std::optional<std::size_t>> pairs(clouds.size());
  for (std::size_t c = 0; c < clouds.size(); ++c) {
    const auto after = std::lower_bound(order.begin(), order.end(), clouds[c],
                                        [&](std::size_t i, StampNs stamp) { return images[i] < stamp; });
    std::optional<std::size_t> best;
    StampNs best_offset = 0;
    auto consider = [&](std::size_t i) {
      const StampNs offset = images[i] > clouds[c] ? images[i] - clouds[c] : clouds[c] - images[i];
      if (!best || offset < best_offset) {
        best = i;
        best_offset = offset;
      }
    };
    if (after != order.begin()) {
      // The last of the images at the latest stamp before the cloud: go to the first of them.
      auto before = std::prev(after);
      while (before != order.begin() && images[*std::prev(before)] == images[*before]) --before;
      consider(*before);
    }
    if (after != order.end()) consider(*after);
    if (best && best_offset <= max_offset_ns) pairs[c] = best;
  }
  return pairs;
}

// One image stream of a bag, as the first pass found it.
struct ImageStream {
  ImageKind kind;
  std::string topic;
  std::vector<StampNs> stamps;  // in bag order
  std::uint32_t width_px = 0, height_px = 0;
  std::string frame_id;
  std::vector<std::optional<std::size_t>> pairs;  // per cloud
};

// ------------------------------------------------------------------------------- calibration

Eigen::Isometry3d isometry_of(const rosbag_io::TransformMessage& t, const std::function<InputError(std::string)>& fail) {
  Eigen::Quaterniond q(t.rotation_xyzw[3], t.rotation_xyzw[0], t.rotation_xyzw[1], t.rotation_xyzw[2]);
  const double norm = q.norm();
  bool finite = std::isfinite(norm);
  for (double v : t.translation_m) finite = finite && std::isfinite(v);
  if (!finite || std::abs(norm - 1.0) > 1e-3) {
    throw fail("the transform " + t.parent_frame_id + " → " + t.child_frame_id +
               " has a rotation that is not a unit quaternion (norm " + std::to_string(norm) + ") or a non-finite value");
  }
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = q.normalized().toRotationMatrix();
  iso.translation() = Eigen::Vector3d(t.translation_m[0], t.translation_m[1], t.translation_m[2]);
  return iso;
}

// The static transform tree of /tf_static: per child frame its parent and parent_from_child.
class StaticTree {
 public:
  void add(const rosbag_io::TransformMessage& t, const Eigen::Isometry3d& parent_from_child) {
    parents_.insert_or_assign(strip(t.child_frame_id), std::make_pair(strip(t.parent_frame_id), parent_from_child));
  }
  // target_from_source through their common root; nullopt when the frames are not connected.
  std::optional<Eigen::Isometry3d> lookup(const std::string& target, const std::string& source) const {
    const auto a = chain(strip(target));
    const auto b = chain(strip(source));
    if (a.first != b.first) return std::nullopt;
    return a.second.inverse() * b.second;
  }

 private:
  // tf2 ignores a leading slash (a tf 1 habit).
  static std::string strip(const std::string& frame) { return !frame.empty() && frame[0] == '/' ? frame.substr(1) : frame; }
  // The root of `frame` and root_from_frame.
  std::pair<std::string, Eigen::Isometry3d> chain(std::string frame) const {
    Eigen::Isometry3d root_from_frame = Eigen::Isometry3d::Identity();
    for (int depth = 0; depth < 256; ++depth) {  // a cycle ends here rather than looping
      const auto it = parents_.find(frame);
      if (it == parents_.end()) break;
      root_from_frame = it->second.second * root_from_frame;
      frame = it->second.first;
    }
    return {frame, root_from_frame};
  }
  std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> parents_;
};

// ------------------------------------------------------------------------------------ one bag

std::string sequence_name_of(const fs::path& bag) { return bag.stem().string(); }

bool has_topic(const rosbag_io::BagReader& reader, const std::string& topic) { return reader.find_topic(topic) != nullptr; }

class BagSequence {
 public:
  BagSequence(const BagExtractionRequest& request, const fs::path& bag) : request_(request), reader_(bag) {}

  // Pass 1: every message read and checked, the pairing made.
  void scan() {
    const std::string& radar = request_.topics.radar;
    const std::string where = reader_.file().string();
    std::size_t index = 0;
    std::set<StampNs> seen;
    reader_.read_point_clouds(radar, [&](const rosbag_io::PointCloudMessage& cloud) {
      const CloudPoints points = cloud_points(cloud, cloud_failure(index, cloud.stamp_ns));
      if (!seen.insert(cloud.stamp_ns).second) {
        throw InputError(where, 0, radar + ": two clouds have the stamp " + rosbag_io::stamp_text(cloud.stamp_ns) +
                                       " (their files would share a name)");
      }
      if (index == 0) radar_frame_ = cloud.frame_id;
      has_rcs_ = has_rcs_ || points.has_rcs;
      for (const std::string& m : points.missing) missing_fields_.insert(m);
      cloud_stamps_.push_back(cloud.stamp_ns);
      ++index;
    });
    if (cloud_stamps_.empty()) throw InputError(where, 0, radar + ": no point cloud in the bag");

    add_stream(ImageKind::kThermal, request_.topics.thermal, true);
    add_stream(ImageKind::kLabels, request_.topics.labels, request_.labels_required);
    add_stream(ImageKind::kCamera, request_.topics.camera, request_.camera_required);
    scan_calibration();
  }

  std::size_t frames() const { return cloud_stamps_.size(); }
  std::size_t frames_with_thermal() const {
    for (const ImageStream& s : streams_) {
      if (s.kind == ImageKind::kThermal) return static_cast<std::size_t>(std::count_if(s.pairs.begin(), s.pairs.end(), [](auto& p) { return p.has_value(); }));
    }
    return 0;
  }
  bool has_calibration() const { return calibration_.has_value(); }

  // Pass 2: the files, into `folder` (made).
  void write(const fs::path& folder) const {
    fs::create_directories(folder);
    std::size_t index = 0;
    reader_.read_point_clouds(request_.topics.radar, [&](const rosbag_io::PointCloudMessage& cloud) {
      const CloudPoints points = cloud_points(cloud, cloud_failure(index, cloud.stamp_ns));
      const fs::path file = folder / (stamp_file_stem(cloud.stamp_ns) + ".pcd");
      if (has_rcs_) {
        infer::write_radar_pcd(file, points.points);
      } else {
        infer::write_sensrad_pcd(file, points.points);
      }
      ++index;
    });
    for (const ImageStream& stream : streams_) {
      // Which clouds each image is the image of.
      std::map<std::size_t, std::vector<std::size_t>> clouds_of;
      for (std::size_t c = 0; c < stream.pairs.size(); ++c) {
        if (stream.pairs[c]) clouds_of[*stream.pairs[c]].push_back(c);
      }
      if (clouds_of.empty()) continue;
      const fs::path images = folder / kind_name(stream.kind);
      fs::create_directories(images);
      std::size_t image_index = 0;
      reader_.read_images(stream.topic, [&](const rosbag_io::ImageMessage& image) {
        const auto it = clouds_of.find(image_index++);
        if (it == clouds_of.end()) return;
        for (std::size_t c : it->second) {
          write_image_png(stream.kind, image, images / (stamp_file_stem(cloud_stamps_[c]) + ".png"));
        }
      });
    }
    if (calibration_) infer::write_calibration_file(folder / "calibration.yaml", *calibration_);
    write_file_atomically(folder / "extraction.json", extraction_json().dump(2) + "\n");
  }

 private:
  std::function<InputError(std::string)> cloud_failure(std::size_t index, StampNs stamp) const {
    return [this, index, stamp](const std::string& what) {
      return InputError(reader_.file().string(), 0,
                        request_.topics.radar + ": message " + std::to_string(index) + " (stamp " +
                            rosbag_io::stamp_text(stamp) + "): " + what);
    };
  }

  void add_stream(ImageKind kind, const std::string& topic, bool required) {
    if (topic.empty()) return;
    if (!required && !has_topic(reader_, topic)) {
      spdlog::debug("{}: no {} topic {}: no {} images", reader_.file().string(), kind_name(kind), topic, kind_name(kind));
      return;
    }
    ImageStream stream{kind, topic, {}, 0, 0, {}, {}};
    std::size_t index = 0;
    reader_.read_images(topic, [&](const rosbag_io::ImageMessage& image) {
      auto fail = [&](const std::string& what) {
        return InputError(reader_.file().string(), 0,
                          topic + ": message " + std::to_string(index) + " (stamp " + rosbag_io::stamp_text(image.stamp_ns) + "): " + what);
      };
      check_image(kind, image, fail);
      if (index == 0) {
        stream.width_px = image.width_px;
        stream.height_px = image.height_px;
        stream.frame_id = image.frame_id;
      } else if (image.width_px != stream.width_px || image.height_px != stream.height_px) {
        throw fail("is " + std::to_string(image.width_px) + "x" + std::to_string(image.height_px) + " but the first image is " +
                   std::to_string(stream.width_px) + "x" + std::to_string(stream.height_px));
      }
      stream.stamps.push_back(image.stamp_ns);
      ++index;
    });
    const auto max_offset_ns = static_cast<StampNs>(std::llround(request_.max_pair_offset_ms * 1e6));
    stream.pairs = pair_closest(cloud_stamps_, stream.stamps, max_offset_ns);
    const auto unpaired = std::count_if(stream.pairs.begin(), stream.pairs.end(), [](auto& p) { return !p.has_value(); });
    if (unpaired > 0) {
      spdlog::warn("{}: {} of {} clouds have no {} image within {} ms", reader_.file().string(), unpaired,
                   stream.pairs.size(), kind_name(kind), request_.max_pair_offset_ms);
    }
    streams_.push_back(std::move(stream));
  }

  // The radar→thermal calibration from the thermal camera_info and /tf_static, when the bag has
  // both and they connect the cloud's frame to the image's.
  void scan_calibration() {
    const std::string where = reader_.file().string();
    const ImageStream* thermal = nullptr;
    for (const ImageStream& s : streams_) {
      if (s.kind == ImageKind::kThermal) thermal = &s;
    }
    if (thermal == nullptr) return;
    const std::string info_topic =
        request_.thermal_info_topic.empty() ? camera_info_topic_for(request_.topics.thermal) : request_.thermal_info_topic;
    auto skip = [&](const std::string& why) {
      spdlog::warn("{}: no calibration.yaml ({}): project the sequence with --calib FILE", where, why);
    };
    if (!has_topic(reader_, info_topic)) {
      if (!request_.thermal_info_topic.empty()) reader_.read_camera_infos(info_topic, [](const auto&) {});  // names it
      return skip("no " + info_topic);
    }
    std::optional<rosbag_io::CameraInfoMessage> info;
    reader_.read_camera_infos(info_topic, [&](const rosbag_io::CameraInfoMessage& m) {
      if (!info) info = m;
    });
    if (!info) return skip(info_topic + " holds no message");
    auto info_failure = [&](const std::string& what) { return InputError(where, 0, info_topic + ": " + what); };
    PinholeIntrinsics k;
    k.width_px = static_cast<int>(info->width_px);
    k.height_px = static_cast<int>(info->height_px);
    k.fx_px = info->k[0];
    k.fy_px = info->k[4];
    k.cx_px = info->k[2];
    k.cy_px = info->k[5];
    if (!(k.fx_px > 0) || !(k.fy_px > 0) || !std::isfinite(k.fx_px) || !std::isfinite(k.fy_px) ||
        !std::isfinite(k.cx_px) || !std::isfinite(k.cy_px)) {
      throw info_failure("K holds no pinhole camera (fx " + std::to_string(k.fx_px) + ", fy " + std::to_string(k.fy_px) + ")");
    }
    if (info->width_px != thermal->width_px || info->height_px != thermal->height_px) {
      throw info_failure("is for a " + std::to_string(info->width_px) + "x" + std::to_string(info->height_px) + " image but " +
                         request_.topics.thermal + " images are " + std::to_string(thermal->width_px) + "x" +
                         std::to_string(thermal->height_px));
    }
    for (double d : info->d) {
      if (d != 0) {
        spdlog::warn("{}: {} has lens distortion, which the projection ignores (it assumes rectified images)", where, info_topic);
        break;
      }
    }
    if (!has_topic(reader_, kTfStaticTopic)) return skip(std::string("no ") + kTfStaticTopic);
    StaticTree tree;
    reader_.read_transforms(kTfStaticTopic, [&](const rosbag_io::TransformMessage& t) {
      tree.add(t, isometry_of(t, [&](const std::string& what) { return InputError(where, 0, std::string(kTfStaticTopic) + ": " + what); }));
    });
    const std::string thermal_frame = info->frame_id.empty() ? thermal->frame_id : info->frame_id;
    const auto thermal_from_radar = tree.lookup(thermal_frame, radar_frame_);
    if (!thermal_from_radar) {
      return skip(std::string(kTfStaticTopic) + " does not connect " + (radar_frame_.empty() ? "''" : radar_frame_) +
                  " to " + (thermal_frame.empty() ? "''" : thermal_frame));
    }
    calibration_ = infer::ThermalCalibration{k, *thermal_from_radar};
  }

  nlohmann::ordered_json extraction_json() const {
    using nlohmann::ordered_json;
    ordered_json j;
    j["bag"] = reader_.file().string();
    j["radar_topic"] = request_.topics.radar;
    j["pcd_layout"] = has_rcs_ ? "radar4d" : "sensrad";
    ordered_json streams = ordered_json::object();
    for (const ImageStream& s : streams_) streams[kind_name(s.kind)] = s.topic;
    j["image_topics"] = streams;
    j["max_pair_offset_ms"] = request_.max_pair_offset_ms;
    j["calibration"] = calibration_ ? "camera_info and /tf_static" : "none";
    ordered_json frames = ordered_json::array();
    for (std::size_t c = 0; c < cloud_stamps_.size(); ++c) {
      ordered_json frame;
      frame["pcd"] = stamp_file_stem(cloud_stamps_[c]) + ".pcd";
      frame["radar_stamp"] = rosbag_io::stamp_text(cloud_stamps_[c]);
      for (const ImageStream& s : streams_) {
        if (!s.pairs[c]) continue;
        const StampNs image = s.stamps[*s.pairs[c]];
        frame[std::string(kind_name(s.kind)) + "_stamp"] = rosbag_io::stamp_text(image);
        frame[std::string(kind_name(s.kind)) + "_offset_ms"] =
            (static_cast<double>(image) - static_cast<double>(cloud_stamps_[c])) / 1e6;
      }
      frames.push_back(frame);
    }
    j["frames"] = frames;
    return j;
  }

 public:
  const std::set<std::string>& missing_fields() const { return missing_fields_; }

 private:
  const BagExtractionRequest& request_;
  rosbag_io::BagReader reader_;
  std::vector<StampNs> cloud_stamps_;
  std::string radar_frame_;
  bool has_rcs_ = false;
  std::set<std::string> missing_fields_;
  std::vector<ImageStream> streams_;
  std::optional<infer::ThermalCalibration> calibration_;
};

// A folder being built under a temporary name: removed unless committed.
class StagedFolder {
 public:
  StagedFolder(fs::path staging, fs::path target) : staging_(std::move(staging)), target_(std::move(target)) {
    std::error_code ec;
    fs::remove_all(staging_, ec);  // what a killed run left
  }
  ~StagedFolder() {
    if (committed_) return;
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  StagedFolder(const StagedFolder&) = delete;
  StagedFolder& operator=(const StagedFolder&) = delete;
  const fs::path& folder() const { return staging_; }
  void commit() {
    std::error_code ec;
    fs::remove(target_, ec);  // an empty folder (checked before)
    fs::rename(staging_, target_, ec);
    if (ec) throw std::runtime_error("cannot move " + staging_.string() + " to " + target_.string() + ": " + ec.message());
    committed_ = true;
  }

 private:
  fs::path staging_, target_;
  bool committed_ = false;
};

}  // namespace

bool looks_like_ros1_bag(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  std::ifstream in(file, std::ios::binary);
  char magic[13] = {};
  in.read(magic, 13);
  return in.gcount() == 13 && std::memcmp(magic, "#ROSBAG V2.0\n", 13) == 0;
}

std::vector<ExtractedSequence> extract_bags(const BagExtractionRequest& request) {
  check_topic_name("--radar-topic", request.topics.radar);
  for (const auto& [option, topic] : {std::pair{"--thermal-topic", request.topics.thermal},
                                      std::pair{"--labels-topic", request.topics.labels},
                                      std::pair{"--camera-topic", request.topics.camera}}) {
    if (!topic.empty()) check_topic_name(option, topic);
  }
  if (!(request.max_pair_offset_ms >= 0) || !std::isfinite(request.max_pair_offset_ms)) {
    throw UsageError("--max-pair-offset-ms: expected a non-negative number of milliseconds");
  }
  std::set<std::string> names;
  for (const fs::path& bag : request.bags) {
    std::error_code ec;
    if (!fs::exists(bag, ec)) throw InputError(bag.string(), 0, "no such file");
    if (!looks_like_ros1_bag(bag)) {
      throw InputError(bag.string(), 0,
                       fs::is_directory(bag, ec) ? "is a folder, expected a ROS 1 bag (.bag)"
                                                 : "is not a ROS 1 bag (it does not start with #ROSBAG V2.0; ROS 2 bags, "
                                                   ".db3 or .mcap, are not read)");
    }
    if (!names.insert(sequence_name_of(bag)).second) {
      throw UsageError("two bags are named " + sequence_name_of(bag) + ": their sequences would share a folder");
    }
  }

  // Pass 1 over every bag before anything is written.
  std::vector<std::unique_ptr<BagSequence>> sequences;
  for (const fs::path& bag : request.bags) {
    sequences.push_back(std::make_unique<BagSequence>(request, bag));
    sequences.back()->scan();
    for (const std::string& field : sequences.back()->missing_fields()) {
      spdlog::warn("{}: {} clouds have no {} field: it reads as 0", bag.string(), request.topics.radar, field);
    }
  }
  for (const fs::path& bag : request.bags) {
    const fs::path target = request.out / sequence_name_of(bag);
    std::error_code ec;
    if (fs::exists(target, ec) && !(fs::is_directory(target, ec) && fs::is_empty(target, ec))) {
      throw UsageError(target.string() + " already exists and is not empty; choose another --out");
    }
  }

  std::vector<ExtractedSequence> extracted;
  for (std::size_t i = 0; i < request.bags.size(); ++i) {
    const std::string name = sequence_name_of(request.bags[i]);
    std::error_code ec;
    fs::create_directories(request.out, ec);
    if (ec) throw UsageError("cannot create output folder " + request.out.string() + ": " + ec.message());
    StagedFolder staged(request.out / ("." + name + ".extracting"), request.out / name);
    sequences[i]->write(staged.folder());
    staged.commit();
    extracted.push_back({name, request.out / name, sequences[i]->frames(), sequences[i]->frames_with_thermal(),
                         sequences[i]->has_calibration()});
  }
  return extracted;
}

std::function<void(BagExtractionRequest&)> add_bag_topic_options(CLI::App& command, bool camera_images) {
  auto defaults = std::make_shared<BagExtractionRequest>();
  if (!camera_images) defaults->topics.camera.clear();
  CLI::Option* labels =
      command.add_option("--labels-topic", defaults->topics.labels, "Bag topic of person-id images (used when present)")
          ->capture_default_str();
  CLI::Option* camera = nullptr;
  if (camera_images) {
    camera = command.add_option("--camera-topic", defaults->topics.camera, "Bag topic of color images (used when present)")
                 ->capture_default_str();
  }
  command.add_option("--radar-topic", defaults->topics.radar, "Bag topic of the radar clouds (sensor_msgs/PointCloud2)")
      ->capture_default_str();
  command.add_option("--thermal-topic", defaults->topics.thermal,
                     "Bag topic of the thermal images (sensor_msgs/Image; '' for radar only)")
      ->capture_default_str();
  command.add_option("--thermal-info-topic", defaults->thermal_info_topic,
                     "Bag topic of the thermal camera_info (default: beside --thermal-topic)");
  command.add_option("--max-pair-offset-ms", defaults->max_pair_offset_ms,
                     "An image further in time from a cloud than this is not paired with it")
      ->capture_default_str();
  return [defaults, labels, camera](BagExtractionRequest& request) {
    request.topics = defaults->topics;
    request.thermal_info_topic = defaults->thermal_info_topic;
    request.max_pair_offset_ms = defaults->max_pair_offset_ms;
    request.labels_required = labels->count() > 0 && !defaults->topics.labels.empty();
    request.camera_required = camera != nullptr && camera->count() > 0 && !defaults->topics.camera.empty();
  };
}

}  // namespace radar4d::app
