#include "infer/io/pcd_header.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace radar4d::infer::pcd {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kMaxPoints = 100'000'000;
constexpr std::size_t kMaxHeaderLines = 64;

std::string printable(const std::string& text) {
  std::string out;
  for (char c : text.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out;
}

std::vector<std::string> split(const std::string& line) {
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

// The line starting at `pos` (without its '\n'); `pos` moves past it.
std::string next_line(const std::string& bytes, size_t& pos) {
  const size_t end = bytes.find('\n', pos);
  std::string line = bytes.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
  pos = end == std::string::npos ? bytes.size() : end + 1;
  return line;
}

class Validator {
 public:
  Validator(const std::string& file, const std::string& bytes) : file_(file), bytes_(bytes) {}

  PcdHeader validate() {
    size_t pos = 0;
    int line_number = 0;
    std::vector<std::string> names, types;
    std::vector<std::uint64_t> sizes, counts;
    while (true) {
      if (pos >= bytes_.size()) fail(line_number, "the header ends without a DATA line");
      const std::string line = next_line(bytes_, pos);
      ++line_number;
      if (line_number > static_cast<int>(kMaxHeaderLines)) {
        fail(line_number, "no DATA line within the first 64 lines: not a PCD header");
      }
      std::vector<std::string> words = split(line);
      if (words.empty() || words[0][0] == '#') continue;
      const std::string key = words[0];
      words.erase(words.begin());
      if (key == "VERSION") {
      } else if (key == "FIELDS") {
        names = words;
        header_.fields_line = line_number;
      } else if (key == "SIZE") {
        for (const auto& w : words) sizes.push_back(unsigned_value(w, line_number, "SIZE"));
      } else if (key == "TYPE") {
        types = words;
      } else if (key == "COUNT") {
        for (const auto& w : words) counts.push_back(unsigned_value(w, line_number, "COUNT"));
      } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
        if (words.size() != 1) fail(line_number, key + " needs one value");
        const std::uint64_t v = unsigned_value(words[0], line_number, key);
        (key == "WIDTH" ? header_.width : key == "HEIGHT" ? header_.height : header_.points) = v;
        if (key == "HEIGHT") height_given_ = true;
      } else if (key == "VIEWPOINT") {
      } else if (key == "DATA") {
        if (words.size() != 1) fail(line_number, "DATA needs one value");
        header_.data_line = line_number;
        header_.body_offset = pos;
        check_fields(line_number, names, types, sizes, counts);
        check_body(words[0], line_number);
        return header_;
      } else {
        fail(line_number, "unknown header entry '" + printable(key) + "': not a PCD file");
      }
    }
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const { throw InputError(file_, line, what); }

  std::uint64_t unsigned_value(const std::string& word, int line, const std::string& what) const {
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(word.c_str(), &end, 10);
    if (word.empty() || word[0] == '-' || *end != '\0' || errno == ERANGE) {
      fail(line, what + ": expected an unsigned integer, got '" + printable(word) + "'");
    }
    return v;
  }

  void check_fields(int line, const std::vector<std::string>& names, const std::vector<std::string>& types,
                    const std::vector<std::uint64_t>& sizes, std::vector<std::uint64_t> counts) {
    if (names.empty()) fail(line, "the header has no FIELDS");
    if (names.size() > 1024) fail(line, "more than 1024 fields");
    if (counts.empty()) counts.assign(names.size(), 1);
    if (sizes.size() != names.size() || types.size() != names.size() || counts.size() != names.size()) {
      fail(line, "FIELDS, SIZE, TYPE and COUNT differ in length (" + std::to_string(names.size()) + ", " +
                     std::to_string(sizes.size()) + ", " + std::to_string(types.size()) + ", " +
                     std::to_string(counts.size()) + ")");
    }
    for (size_t i = 0; i < names.size(); ++i) {
      const std::string& t = types[i];
      const std::uint64_t size = sizes[i];
      const bool ok = (t == "F" && (size == 4 || size == 8)) ||
                      ((t == "I" || t == "U") && (size == 1 || size == 2 || size == 4 || size == 8));
      if (!ok) {
        fail(line, "field '" + printable(names[i]) + "' has TYPE " + printable(t) + " with SIZE " + std::to_string(size));
      }
      if (counts[i] < 1 || counts[i] > 65536) fail(line, "field '" + printable(names[i]) + "' has an impossible COUNT");
      header_.fields.push_back({names[i], t[0], static_cast<std::uint32_t>(size), static_cast<std::uint32_t>(counts[i])});
      header_.point_step += size * counts[i];
      header_.values_per_point += counts[i];
    }
    if (!height_given_ || header_.height == 0) header_.height = 1;
    // Bounded before they are multiplied, so a product cannot wrap around.
    if (header_.width > kMaxPoints || header_.height > kMaxPoints || header_.points > kMaxPoints) {
      fail(line, "more than 1e8 points");
    }
    if (header_.points != header_.width * header_.height) {
      fail(line, "POINTS (" + std::to_string(header_.points) + ") differs from WIDTH × HEIGHT (" +
                     std::to_string(header_.width) + " × " + std::to_string(header_.height) + ")");
    }
  }

  void check_body(const std::string& encoding, int line) {
    const size_t available = bytes_.size() - header_.body_offset;
    const std::uint64_t need = header_.points * header_.point_step;
    if (encoding == "binary") {
      header_.data = PcdData::kBinary;
      if (available != need && !is_pcl_page_padding(available - need)) {
        fail(line, std::string(available < need ? "truncated" : "too long") + ": the header says " +
                       std::to_string(header_.points) + " points of " + std::to_string(header_.point_step) +
                       " bytes (" + std::to_string(need) + " bytes), the file has " + std::to_string(available) +
                       " bytes of point data");
      }
    } else if (encoding == "binary_compressed") {
      header_.data = PcdData::kBinaryCompressed;
      if (available < 8) fail(line, "truncated compressed data");
      std::uint32_t compressed = 0, uncompressed = 0;
      std::memcpy(&compressed, bytes_.data() + header_.body_offset, 4);
      std::memcpy(&uncompressed, bytes_.data() + header_.body_offset + 4, 4);
      if (uncompressed != need) fail(line, "the compressed size record does not match POINTS");
      if (compressed > available - 8) fail(line, "truncated compressed data");
    } else if (encoding == "ascii") {
      header_.data = PcdData::kAscii;
      size_t pos = header_.body_offset, rows = 0;
      int row_line = line;
      while (pos < bytes_.size()) {
        const std::string row = next_line(bytes_, pos);
        ++row_line;
        const auto words = split(row);
        if (words.empty()) continue;
        if (words.size() != header_.values_per_point) {
          fail(row_line, "expected " + std::to_string(header_.values_per_point) + " values, found " +
                             std::to_string(words.size()));
        }
        for (const auto& w : words) {
          char* stop = nullptr;
          std::strtod(w.c_str(), &stop);
          if (*stop != '\0') fail(row_line, "'" + printable(w) + "' is not a number");
        }
        if (++rows > header_.points) {
          fail(row_line, "more rows than POINTS (" + std::to_string(header_.points) + ")");
        }
      }
      if (rows != header_.points) {
        fail(row_line, "expected " + std::to_string(header_.points) + " rows, found " + std::to_string(rows));
      }
    } else {
      fail(line, "unknown DATA encoding '" + printable(encoding) + "'");
    }
  }

  // PCL's writeBinary makes the file one memory page longer than the point data (it stretches
  // the file to page size + data size before mapping it), so after the points come zeros up to
  // exactly page + data bytes. That padding, and nothing else, may follow the points: any other
  // excess means the header says fewer points than the file holds.
  bool is_pcl_page_padding(std::uint64_t extra) const {
    const std::uint64_t page = header_.body_offset + extra;  // the file size less the point data
    if (page < 4096 || page > 65536 || (page & (page - 1)) != 0) return false;
    return bytes_.find_first_not_of('\0', bytes_.size() - extra) == std::string::npos;
  }

  const std::string& file_;
  const std::string& bytes_;
  PcdHeader header_;
  bool height_given_ = false;
};

std::size_t datatype_size(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: case pcl::PCLPointField::UINT8: return 1;
    case pcl::PCLPointField::INT16: case pcl::PCLPointField::UINT16: return 2;
    case pcl::PCLPointField::INT32: case pcl::PCLPointField::UINT32: case pcl::PCLPointField::FLOAT32: return 4;
    case pcl::PCLPointField::INT64: case pcl::PCLPointField::UINT64: case pcl::PCLPointField::FLOAT64: return 8;
    default: return 0;
  }
}

// One value of any PCD datatype, as double.
double read_value(const std::uint8_t* at, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: { std::int8_t v; std::memcpy(&v, at, 1); return v; }
    case pcl::PCLPointField::UINT8: { std::uint8_t v; std::memcpy(&v, at, 1); return v; }
    case pcl::PCLPointField::INT16: { std::int16_t v; std::memcpy(&v, at, 2); return v; }
    case pcl::PCLPointField::UINT16: { std::uint16_t v; std::memcpy(&v, at, 2); return v; }
    case pcl::PCLPointField::INT32: { std::int32_t v; std::memcpy(&v, at, 4); return v; }
    case pcl::PCLPointField::UINT32: { std::uint32_t v; std::memcpy(&v, at, 4); return v; }
    case pcl::PCLPointField::INT64: { std::int64_t v; std::memcpy(&v, at, 8); return static_cast<double>(v); }
    case pcl::PCLPointField::UINT64: { std::uint64_t v; std::memcpy(&v, at, 8); return static_cast<double>(v); }
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy(&v, at, 4); return v; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy(&v, at, 8); return v; }
    default: return 0.0;
  }
}

}  // namespace

void quiet_pcl() {
  static const bool once = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
    return true;
  }();
  (void)once;
}

std::optional<std::size_t> PcdHeader::find(std::string_view name) const {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].name == name) return i;
  }
  return std::nullopt;
}

std::string PcdHeader::field_names() const {
  std::string out;
  for (const auto& f : fields) {
    if (out.size() > 200) return out + " ...";
    out += (out.empty() ? "" : " ") + printable(f.name);
  }
  return out;
}

std::string read_pcd_bytes(const fs::path& file) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (!fs::exists(status)) throw InputError(file.string(), 0, "no such file");
  if (fs::is_directory(status)) throw InputError(file.string(), 0, "is a directory, not a PCD file");
  if (!fs::is_regular_file(status)) throw InputError(file.string(), 0, "not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "cannot open for reading");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw InputError(file.string(), 0, "cannot read");
  std::string text = std::move(bytes).str();
  if (text.empty()) throw InputError(file.string(), 0, "the file is empty: not a PCD file");
  return text;
}

PcdHeader validate_pcd(const std::string& file, const std::string& bytes) { return Validator(file, bytes).validate(); }

int ascii_line_of_point(const PcdHeader& header, const std::string& bytes, std::size_t index) {
  if (header.data != PcdData::kAscii) return 0;
  size_t pos = header.body_offset, rows = 0;
  int line = header.data_line;
  while (pos < bytes.size()) {
    const std::string row = next_line(bytes, pos);
    ++line;
    if (split(row).empty()) continue;
    if (rows++ == index) return line;
  }
  return 0;
}

struct PcdCloud::Impl {
  std::string file;
  PcdHeader header;
  std::string ascii_bytes;  // kept for the line numbers of ASCII rows in messages
  pcl::PCLPointCloud2 cloud;
  std::size_t count = 0;
};

PcdCloud::PcdCloud(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PcdCloud::PcdCloud(PcdCloud&&) noexcept = default;
PcdCloud& PcdCloud::operator=(PcdCloud&&) noexcept = default;
PcdCloud::~PcdCloud() = default;

PcdCloud PcdCloud::read(const fs::path& path) {
  auto impl = std::make_unique<Impl>();
  impl->file = path.string();
  {
    std::string bytes = read_pcd_bytes(path);
    impl->header = validate_pcd(impl->file, bytes);
    if (impl->header.data == PcdData::kAscii) impl->ascii_bytes = std::move(bytes);
  }
  quiet_pcl();
  pcl::PCDReader reader;
  int status = 0;
  try {
    status = reader.read(impl->file, impl->cloud);
  } catch (const std::exception& e) {
    // PCL's header parser reads on past DATA while the lines look like header lines: binary data
    // whose first "line" is just DATA makes it index a second word that is not there
    // (std::out_of_range, which PCL does not catch). The file is well formed; PCL cannot read it.
    throw InputError(impl->file, impl->header.data_line,
                     std::string("PCL's reader cannot read this file (") + e.what() +
                         "): it reads the data after this line as more header lines when the data starts like one");
  }
  if (status != 0) throw InputError(impl->file, 0, "not a readable PCD file");

  // PCL keeps the header's fields in order; anything else means it read another file than the
  // one checked (changed in between) and nothing below may trust it.
  const PcdHeader& header = impl->header;
  const auto& fields = impl->cloud.fields;
  impl->count = static_cast<std::size_t>(impl->cloud.width) * impl->cloud.height;
  bool same = fields.size() == header.fields.size() && impl->count == header.points &&
              impl->cloud.point_step == header.point_step &&
              impl->cloud.data.size() >= impl->count * impl->cloud.point_step;
  for (std::size_t i = 0; same && i < fields.size(); ++i) {
    same = fields[i].name == header.fields[i].name && datatype_size(fields[i].datatype) == header.fields[i].size &&
           fields[i].count == header.fields[i].count &&
           fields[i].offset + std::uint64_t{header.fields[i].size} * fields[i].count <= impl->cloud.point_step;
  }
  if (!same) throw InputError(impl->file, 0, "PCL read the file differently from its checked header (changed while read?)");
  return PcdCloud(std::move(impl));
}

const std::string& PcdCloud::file() const { return impl_->file; }
const PcdHeader& PcdCloud::header() const { return impl_->header; }
std::size_t PcdCloud::size() const { return impl_->count; }

double PcdCloud::value(std::size_t point, std::size_t field) const {
  const auto& f = impl_->cloud.fields.at(field);
  if (point >= impl_->count) throw std::logic_error("PcdCloud::value: point index out of range");
  return read_value(impl_->cloud.data.data() + point * impl_->cloud.point_step + f.offset, f.datatype);
}

double PcdCloud::finite_value(std::size_t point, std::size_t field) const {
  const double v = value(point, field);
  if (std::isnan(v)) fail_at_point(point, "field '" + printable(impl_->header.fields[field].name) + "' is NaN");
  if (std::isinf(v)) {
    fail_at_point(point, "field '" + printable(impl_->header.fields[field].name) + "' is " + (v > 0 ? "+inf" : "-inf"));
  }
  return v;
}

float PcdCloud::finite_float(std::size_t point, std::size_t field) const {
  const double v = finite_value(point, field);
  if (std::abs(v) > std::numeric_limits<float>::max()) {
    fail_at_point(point, "field '" + printable(impl_->header.fields[field].name) + "' is " + std::to_string(v) +
                             ", beyond the float range");
  }
  return static_cast<float>(v);
}

void PcdCloud::fail_at_point(std::size_t point, const std::string& what) const {
  const int line = ascii_line_of_point(impl_->header, impl_->ascii_bytes, point);
  throw InputError(impl_->file, line, "point " + std::to_string(point) + ": " + what);
}

void PcdCloud::fail_at_fields(const std::string& what) const {
  throw InputError(impl_->file, impl_->header.fields_line, what);
}

void write_float_pcd(const fs::path& file, const std::vector<std::string>& field_names,
                     const std::vector<float>& values) {
  if (field_names.empty() || values.size() % field_names.size() != 0) {
    throw std::logic_error("write_float_pcd: values do not divide into points");
  }
  quiet_pcl();
  const std::size_t count = values.size() / field_names.size();
  pcl::PCLPointCloud2 cloud;
  cloud.width = static_cast<std::uint32_t>(count);
  cloud.height = 1;
  cloud.is_dense = true;
  cloud.point_step = static_cast<std::uint32_t>(field_names.size() * sizeof(float));
  cloud.row_step = static_cast<std::uint32_t>(count * cloud.point_step);
  for (std::size_t i = 0; i < field_names.size(); ++i) {
    pcl::PCLPointField field;
    field.name = field_names[i];
    field.offset = static_cast<std::uint32_t>(i * sizeof(float));
    field.datatype = pcl::PCLPointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.data.resize(cloud.row_step);
  if (!values.empty()) std::memcpy(cloud.data.data(), values.data(), cloud.row_step);

  const auto temporary = temporary_path_for(file);
  pcl::PCDWriter writer;
  if (writer.writeBinary(temporary.string(), cloud) != 0) {
    std::error_code ec;
    fs::remove(temporary, ec);
    throw std::runtime_error("cannot write " + file.string());
  }
  commit_temporary(temporary, file);
}

}  // namespace radar4d::infer::pcd
