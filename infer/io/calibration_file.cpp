#include "infer/io/calibration_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/yaml_text.hpp"

namespace radar4d::infer {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxImageSide = 65536;
constexpr double kOrthonormalTolerance = 1e-6;

// YAML 1.2 spells the special floats .nan and .inf (any case, optional sign).
bool is_yaml_special_float(std::string text) {
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.erase(0, 1);
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text == ".nan" || text == ".inf";
}

// The strict reading of one file: every message names the file and the line of the node.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    throw InputError(file_, yaml_line_of(at), what);
  }
  [[noreturn]] void fail(int line, const std::string& what) const { throw InputError(file_, line, what); }

  // A mapping with exactly the keys `keys`: an unknown key is an error at its line, a missing one
  // at the mapping's line.
  void expect_keys(const YAML::Node& node, const std::string& path, const std::vector<std::string>& keys) const {
    if (!node.IsMap()) fail(node, (path.empty() ? std::string("the file") : path) + ": expected a mapping, got " + yaml_describe(node));
    std::set<std::string> seen;
    for (const auto& item : node) {
      if (!item.first.IsScalar()) fail(item.first, where(path) + "keys must be plain words");
      const std::string key = item.first.Scalar();
      if (!seen.insert(key).second) fail(item.first, "duplicate key '" + join(path, key) + "'");
      bool known = false;
      for (const auto& k : keys) known = known || k == key;
      if (!known) {
        std::string expected;
        for (const auto& k : keys) expected += (expected.empty() ? "" : ", ") + k;
        fail(item.first, "unknown key '" + yaml_printable(join(path, key)) + "' (expected: " + expected + ")");
      }
    }
    for (const auto& k : keys) {
      if (!seen.count(k)) fail(node, "missing key '" + join(path, k) + "'");
    }
  }

  double number(const YAML::Node& node, const std::string& what) const {
    // A quoted scalar ("1") is a string in YAML even when its text looks like a number.
    if (!node.IsScalar() || node.Tag() == "!") {
      fail(node, what + ": expected a number, got " + (node.IsScalar() ? "the string " : "") + yaml_describe(node));
    }
    const std::string& text = node.Scalar();
    if (is_yaml_special_float(text)) fail(node, what + ": expected a finite number, got " + yaml_describe(node));
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
      fail(node, what + ": expected a number, got " + yaml_describe(node));
    }
    // strtod also reads "nan" and "inf".
    if (!std::isfinite(value)) fail(node, what + ": expected a finite number, got " + yaml_describe(node));
    return value;
  }

  long long integer(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar() || node.Tag() == "!") {
      fail(node, what + ": expected an integer, got " + (node.IsScalar() ? "the string " : "") + yaml_describe(node));
    }
    const std::string& text = node.Scalar();
    char* end = nullptr;
    errno = 0;
    const long long value = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
      fail(node, what + ": expected an integer, got " + yaml_describe(node));
    }
    return value;
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& what, std::size_t count) const {
    if (!node.IsSequence() || node.size() != count) {
      fail(node, what + ": expected a list of " + std::to_string(count) + " numbers, got " +
                     (node.IsSequence() ? "a list of " + std::to_string(node.size()) : yaml_describe(node)));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) out.push_back(number(node[i], what + "[" + std::to_string(i) + "]"));
    return out;
  }

 private:
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string where(const std::string& path) { return path.empty() ? "" : path + ": "; }

  std::string file_;
};

YAML::Node load_single_document(const std::string& file, const std::string& text) {
  try {
    std::vector<YAML::Node> documents = load_yaml_documents(text);
    if (documents.size() > 1) {
      throw InputError(file, yaml_line_of(documents[1]),
                       "a calibration file holds one YAML document, this one holds " +
                           std::to_string(documents.size()));
    }
    return documents.empty() ? YAML::Node() : documents.front();
  } catch (const YAML::Exception& e) {
    throw InputError(file, e.mark.is_null() ? 0 : e.mark.line + 1, "invalid YAML: " + e.msg);
  }
}

PinholeIntrinsics read_intrinsics(const Reader& r, const YAML::Node& node) {
  r.expect_keys(node, "thermal", {"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px"});
  PinholeIntrinsics k;
  auto side = [&](const char* key) {
    const YAML::Node value = node[key];
    const std::string what = std::string("thermal.") + key;
    const long long v = r.integer(value, what);
    if (v < 1 || v > kMaxImageSide) r.fail(value, what + ": must lie in [1, " + std::to_string(kMaxImageSide) + "], got " + std::to_string(v));
    return static_cast<int>(v);
  };
  auto focal = [&](const char* key) {
    const YAML::Node value = node[key];
    const std::string what = std::string("thermal.") + key;
    const double v = r.number(value, what);
    if (!(v > 0)) r.fail(value, what + ": the focal length must be positive, got " + yaml_describe(value));
    return v;
  };
  k.width_px = side("width_px");
  k.height_px = side("height_px");
  k.fx_px = focal("fx_px");
  k.fy_px = focal("fy_px");
  k.cx_px = r.number(node["cx_px"], "thermal.cx_px");
  k.cy_px = r.number(node["cy_px"], "thermal.cy_px");
  return k;
}

Eigen::Isometry3d read_transform(const Reader& r, const YAML::Node& node) {
  r.expect_keys(node, "thermal_from_radar", {"rotation", "translation_m"});
  const YAML::Node rows = node["rotation"];
  if (!rows.IsSequence() || rows.size() != 3) {
    r.fail(rows, "thermal_from_radar.rotation: expected 3 rows of 3 numbers (row-major), got " +
                     (rows.IsSequence() ? "a list of " + std::to_string(rows.size()) : yaml_describe(rows)));
  }
  Eigen::Matrix3d rotation;
  for (int i = 0; i < 3; ++i) {
    const auto row = r.numbers(rows[i], "thermal_from_radar.rotation[" + std::to_string(i) + "]", 3);
    for (int j = 0; j < 3; ++j) rotation(i, j) = row[j];
  }
  const double error = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(error <= kOrthonormalTolerance)) {
    std::ostringstream what;
    what << "thermal_from_radar.rotation: not orthonormal (RᵀR differs from the identity by up to " << error
         << ", tolerance 1e-6)";
    r.fail(rows, what.str());
  }
  const double det = rotation.determinant();
  if (!(std::abs(det - 1.0) <= kOrthonormalTolerance)) {
    std::ostringstream what;
    what << "thermal_from_radar.rotation: determinant " << det << ", expected +1 (a rotation, not a reflection)";
    r.fail(rows, what.str());
  }
  const auto t = r.numbers(node["translation_m"], "thermal_from_radar.translation_m", 3);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rotation;
  out.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return out;
}

// The shortest text that reads back as exactly `value` (at most 17 significant digits; a
// negative zero stays "-0", so the round trip is bit-exact).
std::string exact(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace

ThermalCalibration read_calibration_file(const fs::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (!fs::exists(status)) throw InputError(name, 0, "no such file");
  if (!fs::is_regular_file(status)) {
    throw InputError(name, 0, fs::is_directory(status) ? "is a directory, not a calibration file" : "not a regular file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(name, 0, "cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(name, 0, "cannot read");

  const YAML::Node root = load_single_document(name, text.str());
  const Reader r(name);
  if (!root.IsDefined() || root.IsNull()) throw InputError(name, 0, "the file is empty: expected a calibration (version: 1, thermal, thermal_from_radar)");
  r.expect_keys(root, "", {"version", "thermal", "thermal_from_radar"});
  const YAML::Node version = root["version"];
  if (r.integer(version, "version") != 1) {
    r.fail(version, "version: unsupported calibration version " + yaml_describe(version) + " (this build reads 1)");
  }
  ThermalCalibration calibration;
  calibration.intrinsics = read_intrinsics(r, root["thermal"]);
  calibration.thermal_from_radar = read_transform(r, root["thermal_from_radar"]);
  return calibration;
}

std::string calibration_yaml(const ThermalCalibration& calibration) {
  const PinholeIntrinsics& k = calibration.intrinsics;
  const Eigen::Matrix3d rotation = calibration.thermal_from_radar.linear();
  const Eigen::Vector3d t = calibration.thermal_from_radar.translation();
  std::string out;
  out += "# radar4d calibration (docs/calibration.md): radar frame (REP 103: x forward, y left, z up) to the\n";
  out += "# thermal camera's optical frame (z forward, x right, y down); p_thermal = R * p_radar + t.\n";
  out += "version: 1\n";
  out += "thermal:\n";
  out += "  width_px: " + std::to_string(k.width_px) + "\n";
  out += "  height_px: " + std::to_string(k.height_px) + "\n";
  out += "  fx_px: " + exact(k.fx_px) + "\n";
  out += "  fy_px: " + exact(k.fy_px) + "\n";
  out += "  cx_px: " + exact(k.cx_px) + "\n";
  out += "  cy_px: " + exact(k.cy_px) + "\n";
  out += "thermal_from_radar:\n";
  out += "  rotation:\n";
  for (int i = 0; i < 3; ++i) {
    out += "    - [" + exact(rotation(i, 0)) + ", " + exact(rotation(i, 1)) + ", " + exact(rotation(i, 2)) + "]\n";
  }
  out += "  translation_m: [" + exact(t.x()) + ", " + exact(t.y()) + ", " + exact(t.z()) + "]\n";
  return out;
}

void write_calibration_file(const fs::path& file, const ThermalCalibration& calibration) {
  write_file_atomically(file, calibration_yaml(calibration));
}

}  // namespace radar4d::infer
