// The radar→thermal calibration file (docs/calibration.md): what is written reads back bit for
// bit, the documented example reads, and every bad file is an InputError naming the file and,
// where there is one, the line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/calibration.hpp"
#include "core/error.hpp"
#include "infer/io/calibration_file.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

using infer::calibration_yaml;
using infer::read_calibration_file;
using infer::ThermalCalibration;
using infer::write_calibration_file;
using ::testing::HasSubstr;

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, 8);
  return b;
}

double deg(double d) { return d * M_PI / 180.0; }

// A few degrees of roll, pitch and yaw on the optical axes, a lever arm and a principal point off
// the centre: every number has a long binary expansion.
ThermalCalibration awkward_calibration() {
  ThermalCalibration c;
  c.intrinsics.width_px = 640;
  c.intrinsics.height_px = 512;
  c.intrinsics.fx_px = 772.5487215612;
  c.intrinsics.fy_px = 771.0000000000001;
  c.intrinsics.cx_px = 322.31415926535897;
  c.intrinsics.cy_px = 249.1 / 3.0;
  const Eigen::Matrix3d body_rotation = (Eigen::AngleAxisd(deg(3.7), Eigen::Vector3d::UnitZ()) *
                                         Eigen::AngleAxisd(deg(-2.2), Eigen::Vector3d::UnitY()) *
                                         Eigen::AngleAxisd(deg(1.3), Eigen::Vector3d::UnitX()))
                                            .toRotationMatrix();
  c.thermal_from_radar.linear() = optical_from_body_axes() * body_rotation;
  c.thermal_from_radar.translation() = Eigen::Vector3d(0.0123456789, -0.1 / 7.0, 1e-17);
  return c;
}

void expect_bit_exact(const ThermalCalibration& want, const ThermalCalibration& got) {
  EXPECT_EQ(got.intrinsics.width_px, want.intrinsics.width_px);
  EXPECT_EQ(got.intrinsics.height_px, want.intrinsics.height_px);
  EXPECT_EQ(bits(got.intrinsics.fx_px), bits(want.intrinsics.fx_px));
  EXPECT_EQ(bits(got.intrinsics.fy_px), bits(want.intrinsics.fy_px));
  EXPECT_EQ(bits(got.intrinsics.cx_px), bits(want.intrinsics.cx_px));
  EXPECT_EQ(bits(got.intrinsics.cy_px), bits(want.intrinsics.cy_px));
  const Eigen::Matrix4d a = want.thermal_from_radar.matrix(), b = got.thermal_from_radar.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(bits(b(r, c)), bits(a(r, c))) << "matrix(" << r << ", " << c << "): " << a(r, c) << " vs " << b(r, c);
    }
  }
}

TEST(CalibrationFile, WriteThenReadIsBitExact) {
  TempDir tmp;
  const ThermalCalibration calibration = awkward_calibration();
  const fs::path file = tmp / "calibration.yaml";
  write_calibration_file(file, calibration);
  EXPECT_TRUE(list_tree(tmp.path()) == std::vector<std::string>{"calibration.yaml"}) << "a temporary file was left";
  EXPECT_EQ(read_bytes(file), calibration_yaml(calibration));
  const ThermalCalibration read = read_calibration_file(file);
  expect_bit_exact(calibration, read);
  // Written again, the same text.
  EXPECT_EQ(calibration_yaml(read), calibration_yaml(calibration));
}

TEST(CalibrationFile, SignedZerosAndRoundNumbersRoundTrip) {
  TempDir tmp;
  ThermalCalibration c;
  c.intrinsics = PinholeIntrinsics::from_hfov(640, 512, deg(45));
  c.thermal_from_radar.linear() = optical_from_body_axes();
  c.thermal_from_radar.linear()(0, 0) = -0.0;
  c.thermal_from_radar.translation() = Eigen::Vector3d(0.0, 0.1, -0.0);
  write_calibration_file(tmp / "c.yaml", c);
  expect_bit_exact(c, read_calibration_file(tmp / "c.yaml"));
  // Short numbers stay short.
  EXPECT_THAT(read_bytes(tmp / "c.yaml"), HasSubstr("  cx_px: 319.5\n"));
  EXPECT_THAT(read_bytes(tmp / "c.yaml"), HasSubstr("translation_m: [0, 0.1, -0]"));
}

const char* const kExample =
    "version: 1\n"
    "thermal:                       # pinhole intrinsics, OpenCV convention, no distortion\n"
    "  width_px: 640\n"
    "  height_px: 512\n"
    "  fx_px: 772.55\n"
    "  fy_px: 772.55\n"
    "  cx_px: 319.5\n"
    "  cy_px: 255.5\n"
    "thermal_from_radar:            # maps radar-frame points (REP 103) into the optical frame\n"
    "  rotation: [[0, -1, 0], [0, 0, -1], [1, 0, 0]]   # row-major 3 x 3, orthonormal, det +1\n"
    "  translation_m: [0.0, 0.1, 0.0]\n";

TEST(CalibrationFile, TheDocumentedExampleReads) {
  TempDir tmp;
  write_text(tmp / "calib.yaml", kExample);
  const ThermalCalibration c = read_calibration_file(tmp / "calib.yaml");
  EXPECT_EQ(c.intrinsics.width_px, 640);
  EXPECT_EQ(c.intrinsics.height_px, 512);
  EXPECT_EQ(c.intrinsics.fx_px, 772.55);
  EXPECT_EQ(c.intrinsics.cy_px, 255.5);
  EXPECT_TRUE(c.thermal_from_radar.linear().isApprox(optical_from_body_axes(), 0.0));
  EXPECT_EQ(c.thermal_from_radar.translation(), Eigen::Vector3d(0.0, 0.1, 0.0));
  // The radar sits 0.1 m below the camera: a point 10 m ahead of it lies 0.1 m below the optical axis.
  const Eigen::Vector3d p = c.thermal_from_radar * Eigen::Vector3d(10, 0, 0);
  EXPECT_EQ(p, Eigen::Vector3d(0, 0.1, 10));

  // The text calibration_yaml writes is the documented layout, block style.
  const std::string written = calibration_yaml(c);
  EXPECT_THAT(written, HasSubstr("version: 1\nthermal:\n  width_px: 640\n  height_px: 512\n  fx_px: 772.55\n"));
  EXPECT_THAT(written, HasSubstr("  rotation:\n    - [0, -1, 0]\n    - [0, 0, -1]\n    - [1, 0, 0]\n"));
}

// A variant of the example with `from` (a whole line) replaced by `to`.
std::string example_with(const std::string& from, const std::string& to) {
  std::string text = kExample;
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("not in the example: " + from);
  text.replace(at, from.size(), to);
  return text;
}

// Reads `text` as a calibration file and expects InputError naming the file, `line` (0: none)
// and every piece of `details`.
void expect_bad(const std::string& name, const std::string& text, int line, const std::vector<std::string>& details) {
  SCOPED_TRACE(name);
  TempDir tmp;
  const fs::path file = tmp / name;
  write_text(file, text);
  try {
    read_calibration_file(file);
    ADD_FAILURE() << name << ": read without an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.line(), line) << e.what();
    const std::string prefix = line > 0 ? file.string() + ":" + std::to_string(line) + ": " : file.string() + ": ";
    EXPECT_THAT(std::string(e.what()), HasSubstr(prefix));
    for (const auto& d : details) EXPECT_THAT(std::string(e.what()), HasSubstr(d));
  }
}

TEST(CalibrationFileErrors, UnknownKeysNameTheirLine) {
  expect_bad("skew.yaml", example_with("  cy_px: 255.5\n", "  cy_px: 255.5\n  skew: 0\n"), 9,
             {"unknown key 'thermal.skew'", "width_px"});
  expect_bad("top.yaml", std::string(kExample) + "distortion: none\n", 12, {"unknown key 'distortion'"});
  expect_bad("nested.yaml", example_with("  translation_m: [0.0, 0.1, 0.0]\n", "  translation_m: [0.0, 0.1, 0.0]\n  scale: 1\n"),
             12, {"unknown key 'thermal_from_radar.scale'"});
  expect_bad("duplicate.yaml", example_with("  fy_px: 772.55\n", "  fy_px: 772.55\n  fx_px: 700\n"), 7,
             {"duplicate key 'thermal.fx_px'"});
}

TEST(CalibrationFileErrors, MissingKeysAreErrors) {
  expect_bad("no_fy.yaml", example_with("  fy_px: 772.55\n", ""), 3, {"missing key 'thermal.fy_px'"});
  expect_bad("no_version.yaml", example_with("version: 1\n", ""), 1, {"missing key 'version'"});
  expect_bad("no_extrinsics.yaml",
             example_with("thermal_from_radar:            # maps radar-frame points (REP 103) into the optical frame\n"
                          "  rotation: [[0, -1, 0], [0, 0, -1], [1, 0, 0]]   # row-major 3 x 3, orthonormal, det +1\n"
                          "  translation_m: [0.0, 0.1, 0.0]\n",
                          ""),
             1, {"missing key 'thermal_from_radar'"});
  expect_bad("no_translation.yaml", example_with("  translation_m: [0.0, 0.1, 0.0]\n", ""), 10,
             {"missing key 'thermal_from_radar.translation_m'"});
}

TEST(CalibrationFileErrors, RotationMustBeARotation) {
  expect_bad("scaled.yaml", example_with("[[0, -1, 0], [0, 0, -1], [1, 0, 0]]", "[[0, -1, 0], [0, 0, -1], [1.01, 0, 0]]"), 10,
             {"thermal_from_radar.rotation: not orthonormal"});
  expect_bad("sheared.yaml", example_with("[[0, -1, 0], [0, 0, -1], [1, 0, 0]]", "[[0, -1, 0.001], [0, 0, -1], [1, 0, 0]]"),
             10, {"not orthonormal"});
  expect_bad("reflection.yaml", example_with("[[0, -1, 0], [0, 0, -1], [1, 0, 0]]", "[[0, 1, 0], [0, 0, -1], [1, 0, 0]]"),
             10, {"determinant -1", "reflection"});
  expect_bad("two_rows.yaml", example_with("[[0, -1, 0], [0, 0, -1], [1, 0, 0]]", "[[0, -1, 0], [0, 0, -1]]"), 10,
             {"expected 3 rows of 3 numbers"});
  expect_bad("short_row.yaml", example_with("[[0, -1, 0], [0, 0, -1], [1, 0, 0]]", "[[0, -1, 0], [0, 0], [1, 0, 0]]"), 10,
             {"thermal_from_radar.rotation[1]: expected a list of 3 numbers"});
  // Within 1e-6 of orthonormal is accepted (rotations printed with fewer digits).
  TempDir tmp;
  write_text(tmp / "rounded.yaml",
             example_with("[[0, -1, 0], [0, 0, -1], [1, 0, 0]]",
                          "[[0.9999999, 0.0004363, 0], [-0.0004363, 0.9999999, 0], [0, 0, 1]]"));
  EXPECT_NO_THROW(read_calibration_file(tmp / "rounded.yaml"));
}

TEST(CalibrationFileErrors, ImpossibleIntrinsicsAreErrors) {
  expect_bad("zero_fx.yaml", example_with("  fx_px: 772.55\n", "  fx_px: 0\n"), 5,
             {"thermal.fx_px: the focal length must be positive"});
  expect_bad("negative_fy.yaml", example_with("  fy_px: 772.55\n", "  fy_px: -772.55\n"), 6, {"thermal.fy_px"});
  expect_bad("zero_width.yaml", example_with("  width_px: 640\n", "  width_px: 0\n"), 3, {"thermal.width_px: must lie in"});
  expect_bad("fractional_height.yaml", example_with("  height_px: 512\n", "  height_px: 512.5\n"), 4,
             {"thermal.height_px: expected an integer"});
}

TEST(CalibrationFileErrors, NonNumericAndNonFiniteValuesAreErrors) {
  expect_bad("word.yaml", example_with("  cx_px: 319.5\n", "  cx_px: centre\n"), 7,
             {"thermal.cx_px: expected a number, got 'centre'"});
  expect_bad("quoted.yaml", example_with("  cx_px: 319.5\n", "  cx_px: \"319.5\"\n"), 7,
             {"thermal.cx_px: expected a number, got the string '319.5'"});
  expect_bad("nan.yaml", example_with("  cy_px: 255.5\n", "  cy_px: .nan\n"), 8, {"thermal.cy_px: expected a finite number, got '.nan'"});
  expect_bad("minus_inf.yaml", example_with("  cy_px: 255.5\n", "  cy_px: -.Inf\n"), 8, {"expected a finite number"});
  expect_bad("inf.yaml", example_with("  cy_px: 255.5\n", "  cy_px: inf\n"), 8, {"thermal.cy_px: expected a finite number"});
  expect_bad("list.yaml", example_with("  fx_px: 772.55\n", "  fx_px: [772.55]\n"), 5, {"thermal.fx_px: expected a number"});
  expect_bad("translation_word.yaml", example_with("[0.0, 0.1, 0.0]", "[0.0, up, 0.0]"), 11,
             {"thermal_from_radar.translation_m[1]: expected a number"});
  expect_bad("translation_two.yaml", example_with("[0.0, 0.1, 0.0]", "[0.0, 0.1]"), 11,
             {"expected a list of 3 numbers, got a list of 2"});
}

TEST(CalibrationFileErrors, BadFilesAreErrors) {
  expect_bad("version.yaml", example_with("version: 1\n", "version: 2\n"), 1, {"unsupported calibration version '2'"});
  expect_bad("syntax.yaml", "version: 1\nthermal: [\n", 3, {"invalid YAML"});
  expect_bad("empty.yaml", "", 0, {"empty"});
  expect_bad("scalar.yaml", "just words\n", 1, {"expected a mapping"});
  expect_bad("two_documents.yaml", std::string(kExample) + "---\n" + kExample, 13, {"one YAML document"});
  // A document starting with ',' makes yaml-cpp 0.7's LoadAll loop forever (tests/fuzz/ found it).
  expect_bad("stray_comma.yaml", ",\n" + std::string(kExample), 1, {"invalid YAML: unexpected ','"});

  TempDir tmp;
  const fs::path missing = tmp / "missing.yaml";
  try {
    read_calibration_file(missing);
    ADD_FAILURE() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing.string());
    EXPECT_EQ(e.line(), 0);
    EXPECT_THAT(std::string(e.what()), HasSubstr(missing.string() + ": no such file"));
  }
  try {
    read_calibration_file(tmp.path());
    ADD_FAILURE() << "a directory was read";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("is a directory"));
  }
}

}  // namespace
}  // namespace radar4d::testing
