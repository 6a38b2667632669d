#include "infer/io/radar_pcd.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <optional>
#include <string_view>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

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

// One value of any PCD datatype, as double.
double read_value(const std::uint8_t* at, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: { std::int8_t v; std::memcpy(&v, at, 1); return v; }
    case pcl::PCLPointField::UINT8: { std::uint8_t v; std::memcpy(&v, at, 1); return v; }
    case pcl::PCLPointField::INT16: { std::int16_t v; std::memcpy(&v, at, 2); return v; }
    case pcl::PCLPointField::UINT16: { std::uint16_t v; std::memcpy(&v, at, 2); return v; }
    case pcl::PCLPointField::INT32: { std::int32_t v; std::memcpy(&v, at, 4); return v; }
    case pcl::PCLPointField::UINT32: { std::uint32_t v; std::memcpy(&v, at, 4); return v; }
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy(&v, at, 4); return v; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy(&v, at, 8); return v; }
    default: return 0.0;
  }
}

std::size_t datatype_size(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: case pcl::PCLPointField::UINT8: return 1;
    case pcl::PCLPointField::INT16: case pcl::PCLPointField::UINT16: return 2;
    case pcl::PCLPointField::INT32: case pcl::PCLPointField::UINT32: case pcl::PCLPointField::FLOAT32: return 4;
    case pcl::PCLPointField::FLOAT64: return 8;
    default: return 0;
  }
}

}  // namespace

void write_radar_pcd(const std::filesystem::path& file, const std::vector<RadarPoint>& points, PcdEncoding encoding) {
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
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(file.string(), 0, "no such file");
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  if (reader.read(file.string(), cloud) != 0) throw InputError(file.string(), 0, "not a readable PCD file");

  struct Source {
    std::optional<std::size_t> offset;
    std::uint8_t datatype = 0;
  };
  Source sources[std::size(kFields)];
  for (const auto& field : cloud.fields) {
    for (std::size_t i = 0; i < std::size(kFields); ++i) {
      if (field.name == kFields[i].name) {
        if (datatype_size(field.datatype) == 0 || field.offset + datatype_size(field.datatype) > cloud.point_step) {
          throw InputError(file.string(), 0, "field '" + field.name + "' has an unusable type or offset");
        }
        sources[i] = {field.offset, field.datatype};
      }
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!sources[axis].offset) throw InputError(file.string(), 0, std::string("no field '") + kFields[axis].name + "'");
  }
  const std::size_t count = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.data.size() < count * cloud.point_step) throw InputError(file.string(), 0, "truncated point data");

  std::vector<RadarPoint> points(count);
  for (std::size_t p = 0; p < count; ++p) {
    const std::uint8_t* record = cloud.data.data() + p * cloud.point_step;
    auto* out = reinterpret_cast<std::uint8_t*>(&points[p]);
    for (std::size_t i = 0; i < std::size(kFields); ++i) {
      if (!sources[i].offset) continue;
      const double value = read_value(record + *sources[i].offset, sources[i].datatype);
      if (kFields[i].datatype == pcl::PCLPointField::FLOAT32) {
        const float v = static_cast<float>(value);
        std::memcpy(out + kFields[i].offset, &v, sizeof v);
      } else {
        const auto v = static_cast<std::uint16_t>(std::clamp(value, 0.0, 65535.0));
        std::memcpy(out + kFields[i].offset, &v, sizeof v);
      }
    }
    RadarPoint& point = points[p];
    const double x = point.x_m, y = point.y_m, z = point.z_m;
    if (!sources[3].offset) point.range_m = static_cast<float>(std::sqrt(x * x + y * y + z * z));
    if (!sources[4].offset) point.azimuth_rad = static_cast<float>(std::atan2(y, x));
    if (!sources[5].offset) point.elevation_rad = static_cast<float>(std::atan2(z, std::hypot(x, y)));
  }
  return points;
}

}  // namespace radar4d::infer
