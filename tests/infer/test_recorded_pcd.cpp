// Recorded PCD layouts (heatmaps-and-datasets.md): this tool's radar.pcd, Sensrad's radar-frame
// fields and the authors' pre-projected files. Each layout written then read gives the same
// floats bit for bit; the layout is recognised from the field names or forced; RCS is derived
// from power and range by the link budget; and every malformed file, of any layout and also
// through read_radar_pcd, is an InputError naming the file (and the line where there is one),
// read in a child process so a crash or a runaway allocation fails one check only.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/radar_point.hpp"
#include "infer/io/radar_pcd.hpp"
#include "infer/io/recorded_pcd.hpp"
#include "tests/support/cli_support.hpp"

#include "tests/support/float_bits.hpp"

namespace radar4d::testing {
namespace {

using infer::PcdEncoding;
using infer::PcdLayout;
using infer::ProjectedPoint;
using infer::RcsModel;
using infer::read_radar_pcd;
using infer::read_recorded_pcd;
using infer::RecordedFrame;
using ::testing::HasSubstr;
using ::testing::Not;

// Finite floats of every exponent, plus a few awkward hand-picked ones.
std::vector<float> varied_floats(std::size_t count, std::uint64_t seed) {
  std::vector<float> out = {0.0f, -0.0f, 1.4e-45f, -1.17549435e-38f, FLT_MAX, -FLT_MAX, 1.0f / 3.0f, 639.0f, 511.0f};
  std::uint64_t state = seed;
  while (out.size() < count) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const float v = from_bits(static_cast<std::uint32_t>(state >> 32));
    if (std::isfinite(v)) out.push_back(v);
  }
  out.resize(count);
  return out;
}

std::vector<RadarPoint> varied_radar_points(std::size_t count) {
  const std::vector<float> f = varied_floats(count * 9, 0x9E3779B97F4A7C15ull);
  std::vector<RadarPoint> points(count);
  for (std::size_t p = 0; p < count; ++p) {
    const float* v = &f[p * 9];
    RadarPoint& r = points[p];
    r.x_m = v[0], r.y_m = v[1], r.z_m = v[2], r.range_m = v[3], r.azimuth_rad = v[4], r.elevation_rad = v[5];
    r.doppler_mps = v[6], r.power_db = v[7], r.rcs_dbsm = v[8];
    r.label = static_cast<std::uint16_t>(p % 3);
    r.instance = static_cast<std::uint16_t>(p * 7919 % 65536);
  }
  return points;
}

std::vector<ProjectedPoint> varied_projected_points(std::size_t count) {
  const std::vector<float> f = varied_floats(count * 5, 12345);
  std::vector<ProjectedPoint> points(count);
  for (std::size_t p = 0; p < count; ++p) {
    const float* v = &f[p * 5];
    points[p] = {v[0], v[1], v[2], v[3], v[4], 0.0f};
  }
  return points;
}

// Realistic points: positive ranges, so RCS is a real derivation.
std::vector<RadarPoint> plausible_radar_points() {
  std::vector<RadarPoint> points;
  for (int i = 0; i < 40; ++i) {
    RadarPoint p;
    p.x_m = 2.0f + 0.37f * i;
    p.y_m = -3.0f + 0.11f * i;
    p.z_m = -0.5f + 0.031f * i;
    const double x = p.x_m, y = p.y_m, z = p.z_m;
    p.range_m = static_cast<float>(std::sqrt(x * x + y * y + z * z));
    p.azimuth_rad = static_cast<float>(std::atan2(y, x));
    p.elevation_rad = static_cast<float>(std::atan2(z, std::hypot(x, y)));
    p.doppler_mps = -4.0f + 0.2f * i;
    p.power_db = 40.0f + 0.75f * i;
    points.push_back(p);
  }
  return points;
}

#define EXPECT_SAME_FLOAT(a, b, what) EXPECT_EQ(bits(a), bits(b)) << what << ": " << (a) << " vs " << (b)

void expect_same_sensrad(const std::vector<RadarPoint>& want, const std::vector<RadarPoint>& got,
                         const RcsModel& model = {}) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t p = 0; p < want.size(); ++p) {
    SCOPED_TRACE("point " + std::to_string(p));
    EXPECT_SAME_FLOAT(got[p].x_m, want[p].x_m, "x");
    EXPECT_SAME_FLOAT(got[p].y_m, want[p].y_m, "y");
    EXPECT_SAME_FLOAT(got[p].z_m, want[p].z_m, "z");
    EXPECT_SAME_FLOAT(got[p].range_m, want[p].range_m, "range");
    EXPECT_SAME_FLOAT(got[p].elevation_rad, want[p].elevation_rad, "elevation");
    EXPECT_SAME_FLOAT(got[p].azimuth_rad, want[p].azimuth_rad, "azimuth");
    EXPECT_SAME_FLOAT(got[p].power_db, want[p].power_db, "power");
    EXPECT_SAME_FLOAT(got[p].doppler_mps, want[p].doppler_mps, "doppler");
    EXPECT_SAME_FLOAT(got[p].rcs_dbsm, model.rcs_dbsm(want[p].power_db, want[p].range_m), "derived rcs");
    EXPECT_EQ(got[p].label, 0);
    EXPECT_EQ(got[p].instance, 0);
  }
}

void expect_same_projected(const std::vector<ProjectedPoint>& want, const std::vector<ProjectedPoint>& got,
                           const RcsModel& model = {}) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t p = 0; p < want.size(); ++p) {
    SCOPED_TRACE("point " + std::to_string(p));
    EXPECT_SAME_FLOAT(got[p].u_px, want[p].u_px, "u");
    EXPECT_SAME_FLOAT(got[p].v_px, want[p].v_px, "v");
    EXPECT_SAME_FLOAT(got[p].range_m, want[p].range_m, "range");
    EXPECT_SAME_FLOAT(got[p].power_db, want[p].power_db, "power");
    EXPECT_SAME_FLOAT(got[p].doppler_mps, want[p].doppler_mps, "doppler");
    EXPECT_SAME_FLOAT(got[p].rcs_dbsm, model.rcs_dbsm(want[p].power_db, want[p].range_m), "derived rcs");
  }
}

void expect_same_radar4d(const std::vector<RadarPoint>& want, const std::vector<RadarPoint>& got) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t p = 0; p < want.size(); ++p) {
    EXPECT_EQ(std::memcmp(&got[p], &want[p], sizeof(RadarPoint)), 0) << "point " << p;
  }
}

// The point data of a binary PCD: everything after "DATA binary\n".
std::size_t body_size(const std::string& bytes) {
  const std::string data_line = "\nDATA binary\n";
  const std::size_t at = bytes.find(data_line);
  return at == std::string::npos ? std::string::npos : bytes.size() - (at + data_line.size());
}

// PCL's writeBinary puts the points right after the header, then pads the file with zeros to
// one memory page more than the point data.
void expect_pcl_binary_layout(const std::string& bytes, std::size_t data_bytes) {
  const std::size_t body = body_size(bytes);
  ASSERT_NE(body, std::string::npos) << "not a binary PCD";
  ASSERT_GE(body, data_bytes);
  EXPECT_EQ(bytes.size(), static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) + data_bytes);
  const std::size_t padding = bytes.size() - (body - data_bytes);
  EXPECT_EQ(bytes.find_first_not_of('\0', padding), std::string::npos) << "PCL's padding is not zeros";
}

// The file without PCL's padding: header and point data only, as other tools write it.
std::string without_padding(const std::string& bytes, std::size_t data_bytes) {
  return bytes.substr(0, bytes.size() - body_size(bytes) + data_bytes);
}

std::string header_line(const std::string& bytes, const std::string& key) {
  const std::size_t at = bytes.find("\n" + key + " ");
  if (at == std::string::npos) return "";
  return bytes.substr(at + 1, bytes.find('\n', at + 1) - at - 1);
}

// An ASCII PCD with `fields` (all F 4) and `rows` of text.
std::string ascii_pcd(const std::string& fields, const std::vector<std::string>& rows,
                      const std::string& points_override = "") {
  std::size_t n = 1;
  for (char c : fields) n += c == ' ';
  std::string size = "SIZE", type = "TYPE", count = "COUNT";
  for (std::size_t i = 0; i < n; ++i) size += " 4", type += " F", count += " 1";
  const std::string points = points_override.empty() ? std::to_string(rows.size()) : points_override;
  std::string text = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\n" + size + "\n" +
                     type + "\n" + count + "\nWIDTH " + points + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
                     points + "\nDATA ascii\n";
  for (const auto& row : rows) text += row + "\n";
  return text;
}

// ---- the link budget ----

TEST(RcsModel, DerivesRcsFromPowerAndRangeByHand) {
  // 58 dB at 20 m with the reference 45 dB: 58 − 45 + 40·log10(2) = 25.0412 dBsm.
  const RcsModel model;
  EXPECT_NEAR(model.rcs_dbsm(58.0f, 20.0f), 25.0412, 1e-4);
  EXPECT_EQ(model.rcs_dbsm(58.0f, 20.0f), static_cast<float>(13.0 + 40.0 * std::log10(2.0)));
  // At the reference range the RCS is the power above the reference.
  EXPECT_EQ(model.rcs_dbsm(45.0f, 10.0f), 0.0f);
  EXPECT_NEAR(model.rcs_dbsm(30.0f, 5.0f), 30.0 - 45.0 + 40.0 * std::log10(0.5), 1e-5);
  // The preset's floor offset is taken off the power first.
  const RcsModel offset{45.0, 3.0};
  EXPECT_NEAR(offset.rcs_dbsm(58.0f, 20.0f), 22.0412, 1e-4);
  const RcsModel other_reference{50.0, 0.0};
  EXPECT_NEAR(other_reference.rcs_dbsm(58.0f, 20.0f), 20.0412, 1e-4);
  // Range 0 marks an invalid point: a finite 0, not −inf.
  EXPECT_EQ(model.rcs_dbsm(58.0f, 0.0f), 0.0f);
  EXPECT_EQ(model.rcs_dbsm(58.0f, -1.0f), 0.0f);
}

TEST(PcdLayout, NamesRoundTrip) {
  for (PcdLayout layout : {PcdLayout::kRadar4d, PcdLayout::kSensrad, PcdLayout::kProjected}) {
    EXPECT_EQ(infer::pcd_layout_from_string(infer::to_string(layout)), layout);
  }
  EXPECT_EQ(infer::to_string(PcdLayout::kRadar4d), "radar4d");
  EXPECT_EQ(infer::to_string(PcdLayout::kSensrad), "sensrad");
  EXPECT_EQ(infer::to_string(PcdLayout::kProjected), "projected");
  EXPECT_FALSE(infer::pcd_layout_from_string("Sensrad"));
  EXPECT_FALSE(infer::pcd_layout_from_string(""));
}

// ---- writers and round trips ----

TEST(RecordedPcd, SensradWrittenThenReadGivesTheSamePoints) {
  TempDir tmp;
  const fs::path file = tmp / "sensrad.pcd";
  const auto varied = varied_radar_points(64);
  infer::write_sensrad_pcd(file, varied);
  EXPECT_TRUE(list_tree(tmp.path()) == std::vector<std::string>{"sensrad.pcd"}) << "a temporary file was left behind";
  const std::string bytes = read_bytes(file);
  EXPECT_EQ(header_line(bytes, "FIELDS"), "FIELDS x y z range elevation azimuth power doppler");
  EXPECT_EQ(header_line(bytes, "SIZE"), "SIZE 4 4 4 4 4 4 4 4");
  EXPECT_EQ(header_line(bytes, "TYPE"), "TYPE F F F F F F F F");
  expect_pcl_binary_layout(bytes, varied.size() * 32);

  const RecordedFrame frame = read_recorded_pcd(file);
  EXPECT_EQ(frame.layout, PcdLayout::kSensrad);
  EXPECT_TRUE(frame.projected_points.empty());
  expect_same_sensrad(varied, frame.radar_points);
  // Forced, the same.
  expect_same_sensrad(varied, read_recorded_pcd(file, PcdLayout::kSensrad).radar_points);
  // Another link budget changes the derived RCS only.
  const RcsModel model{50.0, 2.5};
  expect_same_sensrad(varied, read_recorded_pcd(file, std::nullopt, model).radar_points, model);

  const auto plausible = plausible_radar_points();
  infer::write_sensrad_pcd(file, plausible);
  const RecordedFrame real = read_recorded_pcd(file);
  expect_same_sensrad(plausible, real.radar_points);
  EXPECT_NEAR(real.radar_points[0].rcs_dbsm, 40.0 - 45.0 + 40.0 * std::log10(real.radar_points[0].range_m / 10.0), 1e-4);
}

TEST(RecordedPcd, ProjectedWrittenThenReadGivesTheSamePoints) {
  TempDir tmp;
  const fs::path file = tmp / "projected.pcd";
  const auto points = varied_projected_points(64);
  infer::write_projected_pcd(file, points);
  EXPECT_TRUE(list_tree(tmp.path()) == std::vector<std::string>{"projected.pcd"}) << "a temporary file was left behind";
  const std::string bytes = read_bytes(file);
  EXPECT_EQ(header_line(bytes, "FIELDS"), "FIELDS x y z power doppler");
  EXPECT_EQ(header_line(bytes, "TYPE"), "TYPE F F F F F");
  expect_pcl_binary_layout(bytes, points.size() * 20);

  const RecordedFrame frame = read_recorded_pcd(file);
  EXPECT_EQ(frame.layout, PcdLayout::kProjected);
  EXPECT_TRUE(frame.radar_points.empty());
  expect_same_projected(points, frame.projected_points);
  expect_same_projected(points, read_recorded_pcd(file, PcdLayout::kProjected).projected_points);
}

TEST(RecordedPcd, OwnLayoutReadsAsReadRadarPcdDoesInBinaryAndAscii) {
  TempDir tmp;
  const auto points = varied_radar_points(64);
  for (auto encoding : {PcdEncoding::kBinary, PcdEncoding::kAscii}) {
    const fs::path file = tmp / (encoding == PcdEncoding::kBinary ? "binary.pcd" : "ascii.pcd");
    infer::write_radar_pcd(file, points, encoding);
    SCOPED_TRACE(file.filename().string());
    const RecordedFrame frame = read_recorded_pcd(file);
    EXPECT_EQ(frame.layout, PcdLayout::kRadar4d);
    EXPECT_TRUE(frame.projected_points.empty());
    expect_same_radar4d(points, frame.radar_points);  // rcs, label and instance kept
    expect_same_radar4d(points, read_recorded_pcd(file, PcdLayout::kRadar4d).radar_points);
    expect_same_radar4d(points, read_radar_pcd(file));
  }
}

TEST(RecordedPcd, EmptyCloudsRoundTripInEveryLayout) {
  TempDir tmp;
  infer::write_sensrad_pcd(tmp / "sensrad.pcd", {});
  infer::write_projected_pcd(tmp / "projected.pcd", {});
  infer::write_radar_pcd(tmp / "radar.pcd", {});
  for (const char* name : {"sensrad.pcd", "projected.pcd", "radar.pcd"}) {
    SCOPED_TRACE(name);
    expect_pcl_binary_layout(read_bytes(tmp / name), 0);
  }
  EXPECT_EQ(read_recorded_pcd(tmp / "sensrad.pcd").layout, PcdLayout::kSensrad);
  EXPECT_TRUE(read_recorded_pcd(tmp / "sensrad.pcd").radar_points.empty());
  EXPECT_EQ(read_recorded_pcd(tmp / "projected.pcd").layout, PcdLayout::kProjected);
  EXPECT_TRUE(read_recorded_pcd(tmp / "projected.pcd").projected_points.empty());
  EXPECT_EQ(read_recorded_pcd(tmp / "radar.pcd").layout, PcdLayout::kRadar4d);
}

// The binary body must hold exactly POINTS × point size bytes, but PCL's writeBinary (ours)
// pads its files with zeros to a page more than the data: that padding is accepted, and so are
// files without it; anything else after the points is an error (see the errors below).
TEST(RecordedPcd, BinaryFilesWithAndWithoutPclsPagePaddingRead) {
  TempDir tmp;
  for (std::size_t n : {0u, 1u, 3u, 100u, 1025u, 4096u}) {
    SCOPED_TRACE(std::to_string(n) + " points");
    const auto points = varied_radar_points(n);
    infer::write_radar_pcd(tmp / "radar.pcd", points);
    const std::string bytes = read_bytes(tmp / "radar.pcd");
    expect_pcl_binary_layout(bytes, n * sizeof(RadarPoint));
    expect_same_radar4d(points, read_radar_pcd(tmp / "radar.pcd"));
    write_text(tmp / "exact.pcd", without_padding(bytes, n * sizeof(RadarPoint)));
    expect_same_radar4d(points, read_radar_pcd(tmp / "exact.pcd"));
    expect_same_radar4d(points, read_recorded_pcd(tmp / "exact.pcd").radar_points);
  }
}

// ---- ASCII and the layout rule ----

TEST(RecordedPcd, AsciiFilesOfEachLayoutRead) {
  TempDir tmp;
  const fs::path sensrad = tmp / "sensrad_ascii.pcd";
  write_text(sensrad, ascii_pcd("x y z range elevation azimuth power doppler",
                                {"10 0 0 10 0 0 45 -1.5", "3 4 0 5 0 0.927295 30.25 0.5"}));
  const RecordedFrame s = read_recorded_pcd(sensrad);
  EXPECT_EQ(s.layout, PcdLayout::kSensrad);
  ASSERT_EQ(s.radar_points.size(), 2u);
  EXPECT_EQ(s.radar_points[0].x_m, 10.0f);
  EXPECT_EQ(s.radar_points[0].power_db, 45.0f);
  EXPECT_EQ(s.radar_points[0].doppler_mps, -1.5f);
  EXPECT_EQ(s.radar_points[0].rcs_dbsm, 0.0f);  // 45 dB at 10 m is σ = 1 m²
  EXPECT_EQ(s.radar_points[1].azimuth_rad, 0.927295f);
  EXPECT_EQ(s.radar_points[1].range_m, 5.0f);
  EXPECT_NEAR(s.radar_points[1].rcs_dbsm, 30.25 - 45.0 + 40.0 * std::log10(0.5), 1e-5);

  const fs::path projected = tmp / "projected_ascii.pcd";
  write_text(projected, ascii_pcd("x y z power doppler", {"319.5 255.5 12.75 48 -0.25", "0 511 3.5 20.5 1"}));
  const RecordedFrame p = read_recorded_pcd(projected);
  EXPECT_EQ(p.layout, PcdLayout::kProjected);
  ASSERT_EQ(p.projected_points.size(), 2u);
  EXPECT_EQ(p.projected_points[0].u_px, 319.5f);
  EXPECT_EQ(p.projected_points[0].v_px, 255.5f);
  EXPECT_EQ(p.projected_points[0].range_m, 12.75f);
  EXPECT_EQ(p.projected_points[0].power_db, 48.0f);
  EXPECT_EQ(p.projected_points[0].doppler_mps, -0.25f);
  EXPECT_EQ(p.projected_points[1].v_px, 511.0f);
}

// The authors' pre-projected files as Python writes them: any names for fields 4 and 5, and
// NumPy's `savetxt` number format; and a binary one written with `struct`.
TEST(RecordedPcd, PythonWrittenPreProjectedFilesRead) {
  TempDir tmp;
  const fs::path ascii = tmp / "000042.pcd";
  write_text(ascii,
             "# .PCD v0.7 - Point Cloud Data file format\n"
             "VERSION 0.7\n"
             "FIELDS x y z intensity velocity\n"
             "SIZE 4 4 4 4 4\n"
             "TYPE F F F F F\n"
             "COUNT 1 1 1 1 1\n"
             "WIDTH 3\n"
             "HEIGHT 1\n"
             "VIEWPOINT 0 0 0 1 0 0 0\n"
             "POINTS 3\n"
             "DATA ascii\n"
             "3.125000000000000000e+02 2.012500000000000000e+02 1.275000000000000000e+01 "
             "4.800000000000000000e+01 -1.500000000000000000e+00\n"
             "6.390000000000000000e+02 5.110000000000000000e+02 2.000000000000000000e+01 "
             "5.800000000000000000e+01 0.000000000000000000e+00\n"
             "0.000000000000000000e+00 0.000000000000000000e+00 0.000000000000000000e+00 "
             "0.000000000000000000e+00 2.500000000000000000e-01\n");
  const RecordedFrame frame = read_recorded_pcd(ascii);
  EXPECT_EQ(frame.layout, PcdLayout::kProjected);
  const std::vector<ProjectedPoint> want = {
      {312.5f, 201.25f, 12.75f, 48.0f, -1.5f, 0.0f}, {639.0f, 511.0f, 20.0f, 58.0f, 0.0f, 0.0f},
      {0.0f, 0.0f, 0.0f, 0.0f, 0.25f, 0.0f}};
  expect_same_projected(want, frame.projected_points);
  EXPECT_NEAR(frame.projected_points[1].rcs_dbsm, 25.0412, 1e-4);
  EXPECT_EQ(frame.projected_points[2].rcs_dbsm, 0.0f);  // range 0: an invalid point

  // The same points, binary, written by Python's standard library.
  const fs::path binary = tmp / "000043.pcd";
  const std::string script =
      "import struct,sys\n"
      "pts=[(312.5,201.25,12.75,48.0,-1.5),(639.0,511.0,20.0,58.0,0.0),(0.0,0.0,0.0,0.0,0.25)]\n"
      "h=('# .PCD v0.7 - Point Cloud Data file format\\nVERSION 0.7\\nFIELDS u v range power doppler\\n'\n"
      "   'SIZE 4 4 4 4 4\\nTYPE F F F F F\\nCOUNT 1 1 1 1 1\\nWIDTH %d\\nHEIGHT 1\\n'\n"
      "   'VIEWPOINT 0 0 0 1 0 0 0\\nPOINTS %d\\nDATA binary\\n') % (len(pts), len(pts))\n"
      "f=open(sys.argv[1],'wb'); f.write(h.encode()); f.write(b''.join(struct.pack('<5f',*p) for p in pts))\n";
  write_text(tmp / "write.py", script);
  const CommandResult r = run_command(std::string(RADAR4D_PYTHON) + " " + quote(tmp / "write.py") + " " + quote(binary));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RecordedFrame from_binary = read_recorded_pcd(binary);
  EXPECT_EQ(from_binary.layout, PcdLayout::kProjected);  // `range` in field 3 is allowed
  expect_same_projected(want, from_binary.projected_points);
}

TEST(RecordedPcd, LayoutIsRecognisedFromTheFieldNames) {
  TempDir tmp;
  struct Case {
    std::string fields;
    PcdLayout layout;
  };
  const std::vector<Case> cases = {
      {"x y z range azimuth elevation doppler power rcs label instance", PcdLayout::kRadar4d},
      {"instance label ring z y x power doppler rcs", PcdLayout::kRadar4d},  // any order, extra fields
      {"x y z power rcs", PcdLayout::kRadar4d},                              // five fields, but rcs
      {"x y z range azimuth elevation doppler power", PcdLayout::kRadar4d},  // our order, no rcs yet
      {"x y z", PcdLayout::kRadar4d},
      {"x y z range azimuth", PcdLayout::kRadar4d},  // five fields, our order
      {"x y z range elevation azimuth power doppler", PcdLayout::kSensrad},
      {"x y z range elevation azimuth power doppler ring", PcdLayout::kSensrad},
      {"doppler power azimuth elevation range z y x", PcdLayout::kSensrad},
      {"x y z power doppler", PcdLayout::kProjected},
      {"x y z intensity velocity", PcdLayout::kProjected},
      {"u v range power doppler", PcdLayout::kProjected},
  };
  for (const Case& c : cases) {
    std::size_t n = 1;
    for (char ch : c.fields) n += ch == ' ';
    std::string row;
    for (std::size_t i = 0; i < n; ++i) row += (i ? " " : "") + std::to_string(i + 1);
    const fs::path file = tmp / "case.pcd";
    write_text(file, ascii_pcd(c.fields, {row}));
    const RecordedFrame frame = read_recorded_pcd(file);
    EXPECT_EQ(infer::to_string(frame.layout), infer::to_string(c.layout)) << c.fields;
    EXPECT_EQ(frame.radar_points.size() + frame.projected_points.size(), 1u) << c.fields;
  }
  // Our fields without rcs: RCS comes from the link budget instead of reading 0.
  write_text(tmp / "no_rcs.pcd", ascii_pcd("x y z range azimuth elevation doppler power", {"20 0 0 20 0 0 -1 58"}));
  const RecordedFrame no_rcs = read_recorded_pcd(tmp / "no_rcs.pcd");
  ASSERT_EQ(no_rcs.radar_points.size(), 1u);
  EXPECT_NEAR(no_rcs.radar_points[0].rcs_dbsm, 25.0412, 1e-4);
  EXPECT_TRUE(read_radar_pcd(tmp / "no_rcs.pcd")[0].rcs_dbsm == 0.0f);  // read_radar_pcd reports the file
}

// ---- errors, each checked in a child process ----

struct ReadOutcome {
  enum Kind { kInputError, kOtherException, kNoError, kCrashed } kind = kCrashed;
  std::string message;  // what() of the exception, or what happened
  std::string file;     // InputError::file()
  int line = -1;        // InputError::line()
};

// Runs `read` in a child process with at most 4 GiB of address space.
ReadOutcome outcome_of(const std::function<void()>& read) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return {ReadOutcome::kCrashed, "pipe failed", "", -1};
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return {ReadOutcome::kCrashed, "fork failed", "", -1};
  if (pid == 0) {
    close(pipe_fds[0]);
    limit_address_space(rlim_t{4} << 30);
    std::string report;
    try {
      read();
      report = "N\nread without an error\n";
    } catch (const InputError& e) {
      report = "E\n" + e.file() + "\n" + std::to_string(e.line()) + "\n" + e.what();
    } catch (const std::exception& e) {
      report = std::string("X\n\n\n") + typeid(e).name() + ": " + e.what();
    } catch (...) {
      report = "X\n\n\nan unknown exception";
    }
    const char* at = report.data();
    std::size_t left = report.size();
    while (left > 0) {
      const ssize_t n = write(pipe_fds[1], at, left);
      if (n <= 0) break;
      at += n, left -= static_cast<std::size_t>(n);
    }
    close(pipe_fds[1]);
    _exit(0);
  }
  close(pipe_fds[1]);
  std::string text;
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<std::size_t>(n));
  close(pipe_fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ReadOutcome out;
  if (WIFSIGNALED(status) || text.empty()) {
    out.message = WIFSIGNALED(status) ? std::string("crashed: ") + strsignal(WTERMSIG(status)) : "no report";
    return out;
  }
  const auto lines = split_lines(text);
  out.kind = lines[0] == "E" ? ReadOutcome::kInputError : lines[0] == "X" ? ReadOutcome::kOtherException
                                                                        : ReadOutcome::kNoError;
  if (out.kind == ReadOutcome::kNoError) {
    out.message = lines.size() > 1 ? lines[1] : "";
    return out;
  }
  out.file = lines.size() > 1 ? lines[1] : "";
  out.line = lines.size() > 2 && !lines[2].empty() ? std::stoi(lines[2]) : -1;
  for (std::size_t i = 3; i < lines.size(); ++i) out.message += (i > 3 ? "\n" : "") + lines[i];
  return out;
}

// The read raises InputError naming `file`, with `line` (-1: any line, 0: none) and every
// piece of `details` in its message.
void expect_input_error(const std::function<void()>& read, const fs::path& file, int line,
                        const std::vector<std::string>& details) {
  const ReadOutcome o = outcome_of(read);
  ASSERT_EQ(o.kind, ReadOutcome::kInputError) << file.filename() << ": " << o.message;
  EXPECT_EQ(o.file, file.string());
  EXPECT_THAT(o.message, HasSubstr(file.string()));
  if (line >= 0) {
    EXPECT_EQ(o.line, line) << o.message;
  }
  if (line > 0) {
    EXPECT_THAT(o.message, HasSubstr(file.string() + ":" + std::to_string(line) + ": "));
  }
  for (const auto& d : details) EXPECT_THAT(o.message, HasSubstr(d));
}

void expect_recorded_error(const fs::path& file, int line, const std::vector<std::string>& details,
                           std::optional<PcdLayout> layout = std::nullopt) {
  SCOPED_TRACE(file.filename().string());
  expect_input_error([&] { read_recorded_pcd(file, layout); }, file, line, details);
}

void expect_both_readers_fail(const fs::path& file, int line, const std::vector<std::string>& details) {
  SCOPED_TRACE(file.filename().string());
  expect_input_error([&] { read_recorded_pcd(file); }, file, line, details);
  expect_input_error([&] { read_radar_pcd(file); }, file, line, details);
}

TEST(RecordedPcdErrors, ForcedLayoutMustMatchTheFields) {
  TempDir tmp;
  const fs::path projected = tmp / "projected.pcd", sensrad = tmp / "sensrad.pcd", own = tmp / "radar.pcd";
  infer::write_projected_pcd(projected, varied_projected_points(4));
  infer::write_sensrad_pcd(sensrad, plausible_radar_points());
  infer::write_radar_pcd(own, plausible_radar_points(), PcdEncoding::kAscii);
  // The FIELDS line of PCL's header is line 3.
  expect_recorded_error(projected, 3, {"Sensrad", "missing 'range', 'elevation', 'azimuth'"}, PcdLayout::kSensrad);
  expect_recorded_error(sensrad, 3, {"exactly five fields", "this one has 8"}, PcdLayout::kProjected);
  expect_recorded_error(own, 3, {"exactly five fields", "this one has 11"}, PcdLayout::kProjected);
  // Our own files hold every Sensrad field: forced, they read as Sensrad, RCS derived.
  const RecordedFrame as_sensrad = read_recorded_pcd(own, PcdLayout::kSensrad);
  EXPECT_EQ(as_sensrad.layout, PcdLayout::kSensrad);
  expect_same_sensrad(plausible_radar_points(), as_sensrad.radar_points);
  // A pre-projected file has x, y and z: forced as ours it reads (u, v, range as x, y, z).
  EXPECT_EQ(read_recorded_pcd(projected, PcdLayout::kRadar4d).radar_points.size(), 4u);
}

TEST(RecordedPcdErrors, UnrecognisedFieldsAreAnErrorNamingTheFields) {
  TempDir tmp;
  const fs::path file = tmp / "lidar.pcd";
  write_text(file, ascii_pcd("x y z intensity", {"1 2 3 4"}));
  expect_recorded_error(file, 3, {"cannot tell the layout", "'x y z intensity'"});
  const fs::path five = tmp / "five_with_range.pcd";
  write_text(five, ascii_pcd("x y z range power", {"1 2 3 4 5"}));
  expect_recorded_error(five, 3, {"cannot tell the layout"});
  // Forcing our layout reads it (x, y and z are there).
  EXPECT_EQ(read_recorded_pcd(file, PcdLayout::kRadar4d).radar_points.size(), 1u);
  const fs::path no_x = tmp / "no_x.pcd";
  write_text(no_x, ascii_pcd("y z power doppler rcs", {"1 2 3 4 5"}));
  expect_recorded_error(no_x, 3, {"no field 'x'"});
}

TEST(RecordedPcdErrors, MissingEmptyAndDirectoryAreInputErrors) {
  TempDir tmp;
  expect_both_readers_fail(tmp / "missing.pcd", 0, {"no such file"});
  write_text(tmp / "empty.pcd", "");
  expect_both_readers_fail(tmp / "empty.pcd", 0, {"empty"});
  fs::create_directories(tmp / "folder.pcd");
  expect_both_readers_fail(tmp / "folder.pcd", 0, {"directory"});
}

TEST(RecordedPcdErrors, TruncatedAndOverlongBinaryBodiesAreInputErrors) {
  TempDir tmp;
  const fs::path good = tmp / "good.pcd";
  infer::write_sensrad_pcd(good, plausible_radar_points());
  const std::string padded = read_bytes(good);
  const std::string bytes = without_padding(padded, 40 * 32);
  ASSERT_EQ(body_size(bytes), 40u * 32u);
  // PCL's header is 11 lines; DATA is the last.
  write_text(tmp / "cut.pcd", bytes.substr(0, bytes.size() - 10));
  expect_recorded_error(tmp / "cut.pcd", 11, {"truncated", "40 points of 32 bytes (1280 bytes)", "1270 bytes of point data"});
  write_text(tmp / "cut_to_header.pcd", bytes.substr(0, bytes.size() - 1280));
  expect_recorded_error(tmp / "cut_to_header.pcd", 11, {"truncated", "the file has 0 bytes"});
  write_text(tmp / "long.pcd", bytes + std::string(32, '\0'));
  expect_recorded_error(tmp / "long.pcd", 11, {"40 points of 32 bytes (1280 bytes), the file has 1312 bytes of point data"});
  write_text(tmp / "one_byte_more.pcd", bytes + "x");
  expect_recorded_error(tmp / "one_byte_more.pcd", 11, {"1281 bytes of point data"});
  // PCL's padding must be exactly that: zeros up to a page more than the data.
  write_text(tmp / "padded.pcd", padded);
  EXPECT_EQ(read_recorded_pcd(tmp / "padded.pcd").radar_points.size(), 40u);
  write_text(tmp / "padded_more.pcd", padded + '\0');
  expect_recorded_error(tmp / "padded_more.pcd", 11, {"too long", "40 points of 32 bytes (1280 bytes)"});
  std::string dirty = padded;
  dirty[dirty.size() - 100] = 1;
  write_text(tmp / "padded_dirty.pcd", dirty);
  expect_recorded_error(tmp / "padded_dirty.pcd", 11, {"too long"});
  // A header that says fewer points than the (padded) body holds.
  std::string fewer = padded;
  for (const char* key : {"WIDTH 40\n", "POINTS 40\n"}) {
    const std::string k = key;
    fewer.replace(fewer.find(k), k.size(), k.substr(0, k.find(' ')) + " 39\n");
  }
  write_text(tmp / "fewer_points.pcd", fewer);
  expect_recorded_error(tmp / "fewer_points.pcd", 11, {"too long: the header says 39 points of 32 bytes"});

  // The same through read_radar_pcd, on our own layout.
  infer::write_radar_pcd(good, plausible_radar_points());
  const std::string own = without_padding(read_bytes(good), 40 * 40);
  write_text(tmp / "own_long.pcd", own + std::string(40, '\0'));
  expect_both_readers_fail(tmp / "own_long.pcd", 11, {"the header says 40 points of 40 bytes (1600 bytes), the file has 1640 bytes"});
  write_text(tmp / "own_cut.pcd", own.substr(0, own.size() - 1));
  expect_both_readers_fail(tmp / "own_cut.pcd", 11, {"1599 bytes of point data"});
}

TEST(RecordedPcdErrors, HeaderLyingAboutThePointCountIsAnInputError) {
  TempDir tmp;
  // POINTS ≠ WIDTH × HEIGHT.
  std::string text = ascii_pcd("x y z power doppler", {"1 2 3 4 5", "6 7 8 9 10"});
  const std::string width2 = "WIDTH 2\n";
  text.replace(text.find(width2), width2.size(), "WIDTH 3\n");
  write_text(tmp / "width.pcd", text);
  expect_both_readers_fail(tmp / "width.pcd", 11, {"POINTS (2) differs from WIDTH × HEIGHT (3 × 1)"});
  // More rows than POINTS, and fewer.
  write_text(tmp / "more_rows.pcd", ascii_pcd("x y z power doppler", {"1 2 3 4 5", "6 7 8 9 10", "1 1 1 1 1"}, "2"));
  expect_both_readers_fail(tmp / "more_rows.pcd", 14, {"more rows than POINTS (2)"});
  write_text(tmp / "fewer_rows.pcd", ascii_pcd("x y z power doppler", {"1 2 3 4 5"}, "3"));
  expect_both_readers_fail(tmp / "fewer_rows.pcd", -1, {"expected 3 rows, found 1"});
  // A huge count with no data must not allocate it.
  write_text(tmp / "huge.pcd", ascii_pcd("x y z power doppler", {}, "4000000000"));
  expect_both_readers_fail(tmp / "huge.pcd", 11, {"more than 1e8 points"});
  // WIDTH × HEIGHT that would wrap around 64 bits.
  std::string wrap = ascii_pcd("x y z power doppler", {}, "0");
  wrap.replace(wrap.find("WIDTH 0\nHEIGHT 1\n"), 17, "WIDTH 4611686018427387904\nHEIGHT 4\n");
  write_text(tmp / "wrap.pcd", wrap);
  expect_both_readers_fail(tmp / "wrap.pcd", 11, {"more than 1e8 points"});
  // Binary: 1e8 points promised, a few bytes given.
  std::string binary = read_bytes([&] {
    infer::write_projected_pcd(tmp / "p.pcd", varied_projected_points(2));
    return tmp / "p.pcd";
  }());
  for (const char* key : {"WIDTH 2\n", "POINTS 2\n"}) {
    const std::string k = key;
    binary.replace(binary.find(k), k.size(), k.substr(0, k.find(' ')) + " 100000000\n");
  }
  write_text(tmp / "promise.pcd", binary);
  expect_both_readers_fail(tmp / "promise.pcd", 11, {"truncated", "100000000 points of 20 bytes"});
}

TEST(RecordedPcdErrors, FieldCountMismatchesAreInputErrors) {
  TempDir tmp;
  const std::string good = ascii_pcd("x y z power doppler", {"1 2 3 4 5"});
  struct Case {
    const char* name;
    const char* from;
    const char* to;
  };
  for (const Case c : {Case{"size.pcd", "SIZE 4 4 4 4 4", "SIZE 4 4 4 4"}, Case{"type.pcd", "TYPE F F F F F", "TYPE F F F F F F"},
                       Case{"count.pcd", "COUNT 1 1 1 1 1", "COUNT 1 1 1"}}) {
    std::string text = good;
    text.replace(text.find(c.from), std::strlen(c.from), c.to);
    write_text(tmp / c.name, text);
    expect_both_readers_fail(tmp / c.name, 11, {"FIELDS, SIZE, TYPE and COUNT differ in length"});
  }
  // An ASCII row with a value too many and one too few: the row's line.
  write_text(tmp / "row_long.pcd", ascii_pcd("x y z power doppler", {"1 2 3 4 5", "1 2 3 4 5 6"}));
  expect_both_readers_fail(tmp / "row_long.pcd", 13, {"expected 5 values, found 6"});
  write_text(tmp / "row_short.pcd", ascii_pcd("x y z power doppler", {"1 2 3 4"}));
  expect_both_readers_fail(tmp / "row_short.pcd", 12, {"expected 5 values, found 4"});
  write_text(tmp / "word.pcd", ascii_pcd("x y z power doppler", {"1 2 3 4 5", "1 2 three 4 5"}));
  expect_both_readers_fail(tmp / "word.pcd", 13, {"'three' is not a number"});
}

TEST(RecordedPcdErrors, NonFiniteValuesAreInputErrorsNamingPointAndField) {
  TempDir tmp;
  // ASCII: the row's line, the point index and the field.
  write_text(tmp / "nan.pcd", ascii_pcd("x y z power doppler", {"1 2 3 4 5", "", "1 2 3 4 nan"}, "2"));
  expect_both_readers_fail(tmp / "nan.pcd", 14, {"point 1: field 'doppler' is NaN"});
  write_text(tmp / "inf.pcd", ascii_pcd("x y z range elevation azimuth power doppler", {"1 2 3 4 5 6 inf 8"}));
  expect_both_readers_fail(tmp / "inf.pcd", 12, {"point 0: field 'power' is +inf"});
  write_text(tmp / "minus_inf.pcd", ascii_pcd("x y z power doppler", {"-inf 2 3 4 5"}));
  expect_both_readers_fail(tmp / "minus_inf.pcd", 12, {"point 0: field 'x' is -inf"});
  // Too large for a float.
  write_text(tmp / "huge_value.pcd", ascii_pcd("x y z power doppler", {"1 2 1e39 4 5"}));
  expect_both_readers_fail(tmp / "huge_value.pcd", 12, {"point 0: field 'z'"});

  // Binary, every layout: no line, the point index and the field.
  std::vector<ProjectedPoint> projected = varied_projected_points(20);
  projected[17].doppler_mps = std::numeric_limits<float>::quiet_NaN();
  infer::write_projected_pcd(tmp / "projected_nan.pcd", projected);
  expect_recorded_error(tmp / "projected_nan.pcd", 0, {"point 17: field 'doppler' is NaN"});
  std::vector<RadarPoint> radar = plausible_radar_points();
  radar[3].range_m = std::numeric_limits<float>::infinity();
  infer::write_sensrad_pcd(tmp / "sensrad_inf.pcd", radar);
  expect_recorded_error(tmp / "sensrad_inf.pcd", 0, {"point 3: field 'range' is +inf"});
  radar = plausible_radar_points();
  radar[39].rcs_dbsm = -std::numeric_limits<float>::infinity();
  infer::write_radar_pcd(tmp / "radar_inf.pcd", radar);
  expect_both_readers_fail(tmp / "radar_inf.pcd", 0, {"point 39: field 'rcs' is -inf"});
  radar = plausible_radar_points();
  radar[5].elevation_rad = std::numeric_limits<float>::quiet_NaN();
  infer::write_radar_pcd(tmp / "radar_nan.pcd", radar, PcdEncoding::kAscii);
  expect_both_readers_fail(tmp / "radar_nan.pcd", 11 + 6, {"point 5: field 'elevation' is NaN"});
  // A NaN in a field no reader uses is not an error.
  write_text(tmp / "unused_nan.pcd", ascii_pcd("x y z range elevation azimuth power doppler ring", {"1 2 3 4 5 6 7 8 nan"}));
  EXPECT_EQ(read_recorded_pcd(tmp / "unused_nan.pcd").radar_points.size(), 1u);
  EXPECT_EQ(read_radar_pcd(tmp / "unused_nan.pcd").size(), 1u);
}

// PCL's header parser reads on past DATA while lines look like header lines; binary data whose
// first "line" is just DATA made it throw std::out_of_range out of PCDReader::read (found by
// fuzz_pcd). The file is well formed, so only the message can say why it is refused.
TEST(RecordedPcdErrors, DataThatPclReadsAsAHeaderLineIsAnInputError) {
  TempDir tmp;
  const fs::path good = tmp / "good.pcd";
  infer::write_radar_pcd(good, plausible_radar_points());
  std::string bytes = without_padding(read_bytes(good), 40 * 40);
  const std::size_t body = bytes.size() - 40 * 40;
  ASSERT_EQ(bytes.substr(body - 12, 12), "DATA binary\n");
  bytes.replace(body, 5, "DATA\n");  // x of the first point, then the first byte of its y
  write_text(tmp / "data_line.pcd", bytes);
  expect_both_readers_fail(tmp / "data_line.pcd", 11, {"PCL's reader cannot read this file"});
}

TEST(RecordedPcdErrors, GarbageAndBrokenHeadersAreInputErrors) {
  TempDir tmp;
  std::string garbage;
  std::uint32_t state = 777;
  for (int i = 0; i < 5000; ++i) {
    state = state * 1664525u + 1013904223u;
    garbage.push_back(static_cast<char>(state >> 24));
  }
  write_text(tmp / "garbage.pcd", garbage);
  expect_both_readers_fail(tmp / "garbage.pcd", -1, {});
  write_text(tmp / "cut_header.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z power doppler\n");
  expect_both_readers_fail(tmp / "cut_header.pcd", 3, {"without a DATA line"});
  write_text(tmp / "encoding.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA lzma\n");
  expect_both_readers_fail(tmp / "encoding.pcd", 9, {"unknown DATA encoding 'lzma'"});
  write_text(tmp / "type.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expect_both_readers_fail(tmp / "type.pcd", 9, {"field 'z' has TYPE F with SIZE 3"});
}

}  // namespace
}  // namespace radar4d::testing
