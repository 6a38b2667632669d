#include "infer/io/radar_pcd.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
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

// PCL trusts the header it reads (a bad one can crash it or make it allocate without bound),
// so the header and the size of the body are checked here first. Errors name the line.
class PcdValidator {
 public:
  PcdValidator(std::string file, std::string bytes) : file_(std::move(file)), bytes_(std::move(bytes)) {}

  void validate() {
    size_t pos = 0;
    int line_number = 0;
    while (true) {
      if (pos >= bytes_.size()) fail(line_number, "the header ends without a DATA line");
      const size_t end = bytes_.find('\n', pos);
      const std::string line = bytes_.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
      pos = end == std::string::npos ? bytes_.size() : end + 1;
      ++line_number;
      if (line_number > 64) fail(line_number, "no DATA line within the first 64 lines: not a PCD header");
      std::vector<std::string> words = split(line);
      if (words.empty() || words[0][0] == '#') continue;
      const std::string key = words[0];
      words.erase(words.begin());
      if (key == "VERSION") {
      } else if (key == "FIELDS") {
        fields_ = words;
      } else if (key == "SIZE") {
        for (const auto& w : words) sizes_.push_back(unsigned_value(w, line_number, "SIZE"));
      } else if (key == "TYPE") {
        types_ = words;
      } else if (key == "COUNT") {
        for (const auto& w : words) counts_.push_back(unsigned_value(w, line_number, "COUNT"));
      } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
        if (words.size() != 1) fail(line_number, key + " needs one value");
        const std::uint64_t v = unsigned_value(words[0], line_number, key);
        (key == "WIDTH" ? width_ : key == "HEIGHT" ? height_ : points_) = v;
      } else if (key == "VIEWPOINT") {
      } else if (key == "DATA") {
        if (words.size() != 1) fail(line_number, "DATA needs one value");
        check_fields(line_number);
        check_body(words[0], pos, line_number);
        return;
      } else {
        fail(line_number, "unknown header entry '" + printable(key) + "': not a PCD file");
      }
    }
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const { throw InputError(file_, line, what); }

  static std::string printable(const std::string& text) {
    std::string out;
    for (char c : text.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
    return out;
  }

  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> words;
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      if (j > i) words.push_back(line.substr(i, j - i));
      i = j;
    }
    return words;
  }

  std::uint64_t unsigned_value(const std::string& word, int line, const std::string& what) const {
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(word.c_str(), &end, 10);
    if (word.empty() || word[0] == '-' || *end != '\0' || errno == ERANGE) {
      fail(line, what + ": expected an unsigned integer, got '" + printable(word) + "'");
    }
    return v;
  }

  void check_fields(int line) {
    if (fields_.empty()) fail(line, "the header has no FIELDS");
    if (fields_.size() > 1024) fail(line, "more than 1024 fields");
    if (counts_.empty()) counts_.assign(fields_.size(), 1);
    if (sizes_.size() != fields_.size() || types_.size() != fields_.size() || counts_.size() != fields_.size()) {
      fail(line, "FIELDS, SIZE, TYPE and COUNT differ in length");
    }
    point_step_ = 0;
    for (size_t i = 0; i < fields_.size(); ++i) {
      const std::string& t = types_[i];
      const std::uint64_t size = sizes_[i];
      const bool ok = (t == "F" && (size == 4 || size == 8)) ||
                      ((t == "I" || t == "U") && (size == 1 || size == 2 || size == 4 || size == 8));
      if (!ok) fail(line, "field '" + printable(fields_[i]) + "' has TYPE " + printable(t) + " with SIZE " + std::to_string(size));
      if (counts_[i] < 1 || counts_[i] > 65536) fail(line, "field '" + printable(fields_[i]) + "' has an impossible COUNT");
      point_step_ += size * counts_[i];
      values_per_point_ += counts_[i];
    }
    if (height_ == 0) height_ = 1;
    if (points_ != width_ * height_) fail(line, "POINTS differs from WIDTH × HEIGHT");
    if (points_ > 100'000'000) fail(line, "more than 1e8 points");
  }

  void check_body(const std::string& encoding, size_t body, int line) const {
    const size_t available = bytes_.size() - body;
    if (encoding == "binary") {
      if (available < points_ * point_step_) {
        fail(line, "truncated: " + std::to_string(points_) + " points need " + std::to_string(points_ * point_step_) +
                       " bytes, the file has " + std::to_string(available));
      }
    } else if (encoding == "binary_compressed") {
      if (available < 8) fail(line, "truncated compressed data");
      std::uint32_t compressed = 0, uncompressed = 0;
      std::memcpy(&compressed, bytes_.data() + body, 4);
      std::memcpy(&uncompressed, bytes_.data() + body + 4, 4);
      if (uncompressed != points_ * point_step_) fail(line, "the compressed size record does not match POINTS");
      if (compressed > available - 8) fail(line, "truncated compressed data");
    } else if (encoding == "ascii") {
      size_t pos = body, rows = 0;
      int row_line = line;
      while (pos < bytes_.size()) {
        const size_t end = bytes_.find('\n', pos);
        const std::string row = bytes_.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        pos = end == std::string::npos ? bytes_.size() : end + 1;
        ++row_line;
        const auto words = split(row);
        if (words.empty()) continue;
        if (words.size() != values_per_point_) {
          fail(row_line, "expected " + std::to_string(values_per_point_) + " values, found " + std::to_string(words.size()));
        }
        for (const auto& w : words) {
          char* stop = nullptr;
          std::strtod(w.c_str(), &stop);
          if (*stop != '\0') fail(row_line, "'" + printable(w) + "' is not a number");
        }
        if (++rows > points_) fail(row_line, "more rows than POINTS");
      }
      if (rows != points_) fail(row_line, "expected " + std::to_string(points_) + " rows, found " + std::to_string(rows));
    } else {
      fail(line, "unknown DATA encoding '" + printable(encoding) + "'");
    }
  }

  std::string file_;
  std::string bytes_;
  std::vector<std::string> fields_, types_;
  std::vector<std::uint64_t> sizes_, counts_;
  std::uint64_t width_ = 0, height_ = 0, points_ = 0, point_step_ = 0, values_per_point_ = 0;
};

// PCL prints warnings of its own (an empty cloud, say) that would break our log format.
void quiet_pcl() {
  static const bool once = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
    return true;
  }();
  (void)once;
}

}  // namespace

void write_radar_pcd(const std::filesystem::path& file, const std::vector<RadarPoint>& points, PcdEncoding encoding) {
  quiet_pcl();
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
  {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in) throw InputError(file.string(), 0, "cannot read");
    PcdValidator(file.string(), bytes.str()).validate();
  }
  quiet_pcl();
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
