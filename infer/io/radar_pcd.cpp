#include "infer/io/radar_pcd.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "infer/io/pcd_header.hpp"

namespace radar4d::infer {
namespace {

struct FieldSpec {
  const char* name;
  std::size_t offset;
  std::uint8_t datatype;
};

const FieldSpec kFields[] = {
    {"x", offsetof(RadarPoint, x_m), pcl::PCLPointField::FLOAT32},
    {"y", offsetof(RadarPoint, y_m), pcl::PCLPointField::FLOAT32},
    {"z", offsetof(RadarPoint, z_m), pcl::PCLPointField::FLOAT32},
    {"range", offsetof(RadarPoint, range_m), pcl::PCLPointField::FLOAT32},
    {"azimuth", offsetof(RadarPoint, azimuth_rad), pcl::PCLPointField::FLOAT32},
    {"elevation", offsetof(RadarPoint, elevation_rad), pcl::PCLPointField::FLOAT32},
    {"doppler", offsetof(RadarPoint, doppler_mps), pcl::PCLPointField::FLOAT32},
    {"power", offsetof(RadarPoint, power_db), pcl::PCLPointField::FLOAT32},
    {"rcs", offsetof(RadarPoint, rcs_dbsm), pcl::PCLPointField::FLOAT32},
    {"label", offsetof(RadarPoint, label), pcl::PCLPointField::UINT16},
    {"instance", offsetof(RadarPoint, instance), pcl::PCLPointField::UINT16},
};

}  // namespace

void write_radar_pcd(const std::filesystem::path& file, const std::vector<RadarPoint>& points, PcdEncoding encoding) {
  pcd::quiet_pcl();
  pcl::PCLPointCloud2 cloud;
  cloud.width = static_cast<std::uint32_t>(points.size());
  cloud.height = 1;
  cloud.is_dense = true;
  cloud.point_step = sizeof(RadarPoint);
  cloud.row_step = static_cast<std::uint32_t>(points.size() * sizeof(RadarPoint));
  for (const FieldSpec& f : kFields) {
    pcl::PCLPointField field;
    field.name = f.name;
    field.offset = static_cast<std::uint32_t>(f.offset);
    field.datatype = f.datatype;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.data.resize(cloud.row_step);
  if (!points.empty()) std::memcpy(cloud.data.data(), points.data(), cloud.row_step);

  const auto temporary = temporary_path_for(file);
  pcl::PCDWriter writer;
  const int status = encoding == PcdEncoding::kBinary
                         ? writer.writeBinary(temporary.string(), cloud)
                         : writer.writeASCII(temporary.string(), cloud, Eigen::Vector4f::Zero(),
                                             Eigen::Quaternionf::Identity(), 9);
  if (status != 0) {
    std::error_code ec;
    std::filesystem::remove(temporary, ec);
    throw std::runtime_error("cannot write " + file.string());
  }
  commit_temporary(temporary, file);
}

std::vector<RadarPoint> read_radar_pcd(const std::filesystem::path& file) {
  return pcd::radar_points_from(pcd::PcdCloud::read(file));
}

namespace pcd {

std::vector<RadarPoint> radar_points_from(const PcdCloud& cloud) {
  const PcdHeader& header = cloud.header();
  std::optional<std::size_t> sources[std::size(kFields)];
  for (std::size_t i = 0; i < std::size(kFields); ++i) sources[i] = header.find(kFields[i].name);
  for (int axis = 0; axis < 3; ++axis) {
    if (!sources[axis]) {
      cloud.fail_at_fields(std::string("no field '") + kFields[axis].name + "' (the fields are " + header.field_names() +
                           ")");
    }
  }
  std::vector<RadarPoint> points(cloud.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    auto* out = reinterpret_cast<std::uint8_t*>(&points[p]);
    for (std::size_t i = 0; i < std::size(kFields); ++i) {
      if (!sources[i]) continue;
      if (kFields[i].datatype == pcl::PCLPointField::FLOAT32) {
        const float v = cloud.finite_float(p, *sources[i]);
        std::memcpy(out + kFields[i].offset, &v, sizeof v);
      } else {
        const double value = cloud.finite_value(p, *sources[i]);
        const auto v = static_cast<std::uint16_t>(std::clamp(value, 0.0, 65535.0));
        std::memcpy(out + kFields[i].offset, &v, sizeof v);
      }
    }
    RadarPoint& point = points[p];
    const double x = point.x_m, y = point.y_m, z = point.z_m;
    if (!sources[3]) point.range_m = static_cast<float>(std::sqrt(x * x + y * y + z * z));
    if (!sources[4]) point.azimuth_rad = static_cast<float>(std::atan2(y, x));
    if (!sources[5]) point.elevation_rad = static_cast<float>(std::atan2(z, std::hypot(x, y)));
  }
  return points;
}

}  // namespace pcd

}  // namespace radar4d::infer
