// Internal to infer/io: what every PCD reader of this tool shares. PCL trusts the header it
// reads (a bad one can crash it or make it allocate without bound), so each file is checked
// here first (validate_pcd), then read through PCL (PcdCloud), and every value a reader takes
// from it is checked to be finite. PCL itself stays inside the .cpp files.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/radar_point.hpp"

namespace radar4d::infer::pcd {

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

struct PcdField {
  std::string name;
  char type = 'F';          // F, I or U
  std::uint32_t size = 4;   // bytes per element
  std::uint32_t count = 1;  // elements
};

// The header of a file that passed validate_pcd: field lists of equal length, POINTS =
// WIDTH × HEIGHT, and a body that holds exactly POINTS points (see validate_pcd).
struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0;
  std::uint64_t height = 1;
  std::uint64_t points = 0;
  std::uint64_t point_step = 0;        // bytes per point in binary data
  std::uint64_t values_per_point = 0;  // values per ASCII row (sum of COUNT)
  PcdData data = PcdData::kBinary;
  int fields_line = 0;  // 1-based line of FIELDS, for messages about the field list
  int data_line = 0;    // 1-based line of DATA
  std::size_t body_offset = 0;

  std::optional<std::size_t> find(std::string_view name) const;
  // "x y z power doppler", printable, for messages.
  std::string field_names() const;
};

// The whole file. InputError for a missing file, a directory, an unreadable or an empty file.
std::string read_pcd_bytes(const std::filesystem::path& file);

// Checks the header and that the body holds exactly POINTS points (binary: exactly POINTS ×
// point size bytes, or those followed by the zeros with which PCL's writeBinary pads a file to
// one memory page more than its point data; ASCII: POINTS rows of the right number of numbers).
// InputError naming `file` and the line.
PcdHeader validate_pcd(const std::string& file, const std::string& bytes);

// The 1-based line of the ASCII row that holds point `index` (blank lines are skipped, as
// PCL skips them); 0 for binary data.
int ascii_line_of_point(const PcdHeader& header, const std::string& bytes, std::size_t index);

// A file checked by validate_pcd and then read by PCL. Values are read by header field index.
class PcdCloud {
 public:
  static PcdCloud read(const std::filesystem::path& file);
  PcdCloud(PcdCloud&&) noexcept;
  PcdCloud& operator=(PcdCloud&&) noexcept;
  ~PcdCloud();

  const std::string& file() const;
  const PcdHeader& header() const;
  std::size_t size() const;

  // The first element of field `field` of point `point`, as double.
  double value(std::size_t point, std::size_t field) const;
  // The same as float; InputError "point 17: field 'doppler' is NaN" (with the ASCII row's
  // line) when it is NaN, infinite or beyond the float range.
  float finite_float(std::size_t point, std::size_t field) const;
  // The same check for a double value (integers read into label and instance).
  double finite_value(std::size_t point, std::size_t field) const;

  [[noreturn]] void fail_at_point(std::size_t point, const std::string& what) const;
  [[noreturn]] void fail_at_fields(const std::string& what) const;

 private:
  struct Impl;
  explicit PcdCloud(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// PCL prints warnings of its own (an empty cloud, say) that would break our log format: called
// before every PCL read or write.
void quiet_pcl();

// Writes a float32 cloud with PCL (binary), to a temporary name renamed into place.
// `values` holds field_names.size() values per point, point after point.
void write_float_pcd(const std::filesystem::path& file, const std::vector<std::string>& field_names,
                     const std::vector<float>& values);

// This tool's own layout read from any cloud with x, y and z (radar_pcd.cpp): missing range,
// azimuth and elevation are computed from x, y, z; other missing fields read as 0.
std::vector<RadarPoint> radar_points_from(const PcdCloud& cloud);

}  // namespace radar4d::infer::pcd
