// radar.pcd as a file format: what write_radar_pcd writes must be what PCL itself and an
// independent reader (tests/infer/read_ascii_pcd.py, Python standard library) read, bit for
// bit, in binary and ASCII; read_radar_pcd accepts any field order and extra fields, and
// rejects files it cannot use with an InputError naming the file.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cfloat>
#include <csignal>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "core/error.hpp"
#include "core/radar_point.hpp"
#include "infer/io/radar_pcd.hpp"
#include "tests/support/cli_support.hpp"

#include "tests/support/float_bits.hpp"

namespace radar4d::testing {
namespace {

using infer::PcdEncoding;
using infer::read_radar_pcd;
using infer::write_radar_pcd;

const char* const kFieldNames[] = {"x",         "y",       "z",     "range", "azimuth", "elevation",
                                   "doppler",   "power",   "rcs",   "label", "instance"};
constexpr int kFloatFields = 9;
constexpr int kAllFields = 11;

// The eleven values of a point in contract order: float bit patterns, then label, instance.
std::vector<std::uint64_t> values_of(const RadarPoint& p) {
  return {bits(p.x_m),         bits(p.y_m),       bits(p.z_m),      bits(p.range_m),
          bits(p.azimuth_rad), bits(p.elevation_rad), bits(p.doppler_mps), bits(p.power_db),
          bits(p.rcs_dbsm),    p.label,           p.instance};
}

RadarPoint make_point(std::vector<float> f, std::uint16_t label, std::uint16_t instance) {
  RadarPoint p;
  p.x_m = f[0], p.y_m = f[1], p.z_m = f[2], p.range_m = f[3], p.azimuth_rad = f[4], p.elevation_rad = f[5];
  p.doppler_mps = f[6], p.power_db = f[7], p.rcs_dbsm = f[8];
  p.label = label, p.instance = instance;
  return p;
}

// Hand-picked awkward values, then finite floats with arbitrary bit patterns (every exponent).
std::vector<RadarPoint> varied_points() {
  const float tiny = 1.17549435e-38f;        // FLT_MIN
  const float denormal = 1.4e-45f;           // the smallest denormal
  const float third = 1.0f / 3.0f;
  std::vector<RadarPoint> points = {
      make_point({1.5f, -2.25f, 0.125f, 2.7f, -0.98f, 0.05f, -3.75f, 17.3f, -12.5f}, 0, 0),
      make_point({-0.0f, 0.0f, -1e-7f, 1e-7f, -3.14159274f, 1.57079637f, 0.1f, -0.1f, third}, 1, 1),
      make_point({FLT_MAX, -FLT_MAX, 1e30f, 123456792.0f, tiny, -tiny, denormal, -denormal, 8388609.0f}, 2, 0),
      make_point({41.999996f, -41.999996f, 12.3456789f, 0.500000119f, 0.785398185f, -0.261799395f, 19.9f, 45.0f,
                  -60.0f},
                 1, 65535),
      make_point({3.0e-20f, -7.5e20f, 1.0f, 2.0f, 4.0f, 8.0f, 16.0f, 32.0f, 64.0f}, 65535, 2),
  };
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>(state >> 32);
  };
  while (points.size() < 64) {
    std::vector<float> f;
    while (f.size() < kFloatFields) {
      const float v = from_bits(next());
      if (std::isfinite(v)) f.push_back(v);
    }
    const std::uint16_t instance = next() % 3 == 0 ? 0 : static_cast<std::uint16_t>(next() % 65536);
    points.push_back(make_point(f, static_cast<std::uint16_t>(points.size() % 3), instance));
  }
  return points;
}

void expect_same_points(const std::vector<RadarPoint>& want, const std::vector<RadarPoint>& got,
                        const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  int mismatches = 0;
  for (size_t p = 0; p < want.size(); ++p) {
    const auto a = values_of(want[p]), b = values_of(got[p]);
    for (int f = 0; f < kAllFields; ++f) {
      if (a[f] != b[f] && ++mismatches <= 10) {
        ADD_FAILURE() << what << ": point " << p << " field " << kFieldNames[f] << " wrote " << a[f] << " read "
                      << b[f];
      }
    }
  }
  EXPECT_EQ(mismatches, 0) << what;
}

// The header of a PCD file as PCL reads it.
void expect_contract_fields(const pcl::PCLPointCloud2& cloud) {
  ASSERT_EQ(cloud.fields.size(), static_cast<size_t>(kAllFields));
  std::string names;
  for (const auto& field : cloud.fields) names += (names.empty() ? "" : " ") + field.name;
  EXPECT_EQ(names, "x y z range azimuth elevation doppler power rcs label instance");
  for (int i = 0; i < kAllFields; ++i) {
    EXPECT_EQ(cloud.fields[i].datatype, i < kFloatFields ? pcl::PCLPointField::FLOAT32 : pcl::PCLPointField::UINT16)
        << cloud.fields[i].name;
    EXPECT_EQ(cloud.fields[i].count, 1u) << cloud.fields[i].name;
  }
}

// The points of a PCL cloud, field by field through PCL's own offsets.
std::vector<RadarPoint> points_from_cloud(const pcl::PCLPointCloud2& cloud) {
  std::vector<RadarPoint> out(static_cast<size_t>(cloud.width) * cloud.height);
  for (size_t p = 0; p < out.size(); ++p) {
    const std::uint8_t* record = cloud.data.data() + p * cloud.point_step;
    std::vector<float> f(kFloatFields);
    for (int i = 0; i < kFloatFields; ++i) std::memcpy(&f[i], record + cloud.fields[i].offset, 4);
    std::uint16_t label, instance;
    std::memcpy(&label, record + cloud.fields[9].offset, 2);
    std::memcpy(&instance, record + cloud.fields[10].offset, 2);
    out[p] = make_point(f, label, instance);
  }
  return out;
}

struct AsciiPcd {
  std::vector<std::string> header;  // FIELDS, SIZE, TYPE, COUNT, POINTS lines
  std::vector<std::vector<std::uint64_t>> points;
};

// Runs the Python reader; values come back as float32 bit patterns and integers.
AsciiPcd read_with_python(const fs::path& file) {
  const fs::path script = fs::path(RADAR4D_SOURCE_DIR) / "tests" / "infer" / "read_ascii_pcd.py";
  const CommandResult r = run_command(std::string(RADAR4D_PYTHON) + " " + quote(script) + " " + quote(file));
  AsciiPcd out;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return out;
  const std::vector<std::string> lines = split_lines(r.out);
  for (size_t i = 0; i < lines.size(); ++i) {
    if (i < 5) {
      out.header.push_back(lines[i]);
      continue;
    }
    std::istringstream in(lines[i]);
    std::vector<std::uint64_t> values;
    std::uint64_t v;
    while (in >> v) values.push_back(v);
    out.points.push_back(values);
  }
  return out;
}

void expect_python_reads(const std::vector<RadarPoint>& want, const fs::path& file) {
  const AsciiPcd ascii = read_with_python(file);
  ASSERT_EQ(ascii.header.size(), 5u);
  EXPECT_EQ(ascii.header[0], "FIELDS x y z range azimuth elevation doppler power rcs label instance");
  EXPECT_EQ(ascii.header[1], "SIZE 4 4 4 4 4 4 4 4 4 2 2");
  EXPECT_EQ(ascii.header[2], "TYPE F F F F F F F F F U U");
  EXPECT_EQ(ascii.header[3], "COUNT 1 1 1 1 1 1 1 1 1 1 1");
  EXPECT_EQ(ascii.header[4], "POINTS " + std::to_string(want.size()));
  ASSERT_EQ(ascii.points.size(), want.size());
  int mismatches = 0;
  for (size_t p = 0; p < want.size(); ++p) {
    const auto expected = values_of(want[p]);
    ASSERT_EQ(ascii.points[p].size(), static_cast<size_t>(kAllFields)) << "point " << p;
    for (int f = 0; f < kAllFields; ++f) {
      if (ascii.points[p][f] != expected[f] && ++mismatches <= 10) {
        ADD_FAILURE() << file.filename() << ": point " << p << " field " << kFieldNames[f] << " wrote "
                      << (f < kFloatFields ? std::to_string(from_bits(static_cast<std::uint32_t>(expected[f])))
                                           : std::to_string(expected[f]))
                      << " (bits " << expected[f] << "), the ASCII text reads back as bits " << ascii.points[p][f];
      }
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(RadarPcd, BinaryRoundTripsThroughPclAndOurReader) {
  TempDir tmp;
  const auto points = varied_points();
  const fs::path file = tmp / "radar.pcd";
  write_radar_pcd(file, points, PcdEncoding::kBinary);
  EXPECT_TRUE(list_tree(tmp.path()) == std::vector<std::string>{"radar.pcd"}) << "a temporary file was left behind";
  EXPECT_NE(read_bytes(file).find("\nDATA binary\n"), std::string::npos);

  pcl::PCLPointCloud2 cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(file.string(), cloud), 0);
  expect_contract_fields(cloud);
  EXPECT_EQ(cloud.width * cloud.height, points.size());
  EXPECT_EQ(cloud.point_step, 40u);
  expect_same_points(points, points_from_cloud(cloud), "PCL loadPCDFile");
  expect_same_points(points, read_radar_pcd(file), "read_radar_pcd");
}

TEST(RadarPcd, AsciiIsReadExactlyByAnIndependentReader) {
  TempDir tmp;
  const auto points = varied_points();
  const fs::path file = tmp / "radar.pcd";
  write_radar_pcd(file, points, PcdEncoding::kAscii);
  EXPECT_NE(read_bytes(file).find("\nDATA ascii\n"), std::string::npos);
  expect_python_reads(points, file);

  pcl::PCLPointCloud2 cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(file.string(), cloud), 0);
  expect_contract_fields(cloud);
  expect_same_points(points, read_radar_pcd(file), "read_radar_pcd of the ASCII file");
}

TEST(RadarPcd, EmptyCloudRoundTrips) {
  TempDir tmp;
  for (auto encoding : {PcdEncoding::kBinary, PcdEncoding::kAscii}) {
    const fs::path file = tmp / (encoding == PcdEncoding::kBinary ? "empty_binary.pcd" : "empty_ascii.pcd");
    write_radar_pcd(file, {}, encoding);
    pcl::PCLPointCloud2 cloud;
    EXPECT_EQ(pcl::io::loadPCDFile(file.string(), cloud), 0) << file;
    EXPECT_EQ(cloud.width * cloud.height, 0u) << file;
    EXPECT_TRUE(read_radar_pcd(file).empty()) << file;
  }
  expect_python_reads({}, tmp / "empty_ascii.pcd");
}

// simulate --ascii and the default binary output carry the same points, bit for bit.
TEST(RadarPcd, SimulateAsciiAndBinaryGiveTheSamePoints) {
  TempDir tmp;
  const fs::path scene = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "yard_demo.yaml";
  const std::string common = "simulate " + quote(scene) + " --frames 2 --seed 11 --threads 2 --out ";
  const CommandResult a = run_radar4d(common + quote(tmp / "ascii") + " --ascii");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const CommandResult b = run_radar4d(common + quote(tmp / "binary"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const char* frame : {"000000", "000001"}) {
    const fs::path ascii = tmp / "ascii" / "frames" / frame / "radar.pcd";
    const fs::path binary = tmp / "binary" / "frames" / frame / "radar.pcd";
    EXPECT_NE(read_bytes(ascii).find("\nDATA ascii\n"), std::string::npos) << ascii;
    EXPECT_NE(read_bytes(binary).find("\nDATA binary\n"), std::string::npos) << binary;
    const std::vector<RadarPoint> points = read_radar_pcd(binary);
    EXPECT_GT(points.size(), 100u) << binary;
    SCOPED_TRACE(frame);
    expect_python_reads(points, ascii);
    const fs::path json = fs::path("frames") / frame / "frame.json";
    EXPECT_EQ(read_bytes(tmp / "ascii" / json), read_bytes(tmp / "binary" / json)) << json;
  }
  EXPECT_EQ(read_bytes(tmp / "ascii" / "scene.yaml"), read_bytes(tmp / "binary" / "scene.yaml"));
}

// ---- reading foreign layouts and bad files ----

// A cloud with the contract's fields shuffled, wider types for some, and extra fields.
TEST(RadarPcd, ReaderAcceptsAnyFieldOrderTypesAndExtraFields) {
  TempDir tmp;
  const std::vector<RadarPoint> want = {
      make_point({1.5f, -2.25f, 0.125f, 2.75f, -0.5f, 0.0625f, -3.75f, 17.5f, -12.5f}, 1, 3),
      make_point({-10.0f, 4.0f, -1.0f, 10.8627805f, 2.76108628f, -0.0919009f, 0.25f, 30.0f, 5.0f}, 2, 0),
  };
  // Field, PCL datatype, byte size; "intensity" and "ring" are extra.
  struct Column {
    std::string name;
    std::uint8_t type;
    std::uint32_t size;
  };
  const std::vector<Column> columns = {
      {"intensity", pcl::PCLPointField::FLOAT32, 4}, {"instance", pcl::PCLPointField::UINT32, 4},
      {"z", pcl::PCLPointField::FLOAT32, 4},         {"label", pcl::PCLPointField::UINT8, 1},
      {"rcs", pcl::PCLPointField::FLOAT32, 4},       {"x", pcl::PCLPointField::FLOAT64, 8},
      {"power", pcl::PCLPointField::FLOAT32, 4},     {"doppler", pcl::PCLPointField::FLOAT32, 4},
      {"y", pcl::PCLPointField::FLOAT64, 8},         {"elevation", pcl::PCLPointField::FLOAT32, 4},
      {"azimuth", pcl::PCLPointField::FLOAT32, 4},   {"ring", pcl::PCLPointField::UINT16, 2},
      {"range", pcl::PCLPointField::FLOAT32, 4},
  };
  pcl::PCLPointCloud2 cloud;
  std::uint32_t offset = 0;
  for (const auto& c : columns) {
    pcl::PCLPointField f;
    f.name = c.name, f.offset = offset, f.datatype = c.type, f.count = 1;
    cloud.fields.push_back(f);
    offset += c.size;
  }
  cloud.point_step = offset;
  cloud.width = static_cast<std::uint32_t>(want.size());
  cloud.height = 1;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = true;
  cloud.data.assign(cloud.row_step, 0);
  for (size_t p = 0; p < want.size(); ++p) {
    std::uint8_t* record = cloud.data.data() + p * cloud.point_step;
    const RadarPoint& w = want[p];
    for (size_t i = 0; i < columns.size(); ++i) {
      std::uint8_t* at = record + cloud.fields[i].offset;
      const std::string& n = columns[i].name;
      auto put_f = [&](float v) { std::memcpy(at, &v, 4); };
      auto put_d = [&](double v) { std::memcpy(at, &v, 8); };
      if (n == "intensity") put_f(99.0f);
      if (n == "instance") { const std::uint32_t v = w.instance; std::memcpy(at, &v, 4); }
      if (n == "z") put_f(w.z_m);
      if (n == "label") { const std::uint8_t v = static_cast<std::uint8_t>(w.label); std::memcpy(at, &v, 1); }
      if (n == "rcs") put_f(w.rcs_dbsm);
      if (n == "x") put_d(w.x_m);
      if (n == "power") put_f(w.power_db);
      if (n == "doppler") put_f(w.doppler_mps);
      if (n == "y") put_d(w.y_m);
      if (n == "elevation") put_f(w.elevation_rad);
      if (n == "azimuth") put_f(w.azimuth_rad);
      if (n == "ring") { const std::uint16_t v = 7; std::memcpy(at, &v, 2); }
      if (n == "range") put_f(w.range_m);
    }
  }
  pcl::PCDWriter writer;
  const fs::path binary = tmp / "shuffled_binary.pcd", ascii = tmp / "shuffled_ascii.pcd";
  ASSERT_EQ(writer.writeBinary(binary.string(), cloud), 0);
  ASSERT_EQ(writer.writeASCII(ascii.string(), cloud, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), 9), 0);
  expect_same_points(want, read_radar_pcd(binary), "shuffled binary");
  expect_same_points(want, read_radar_pcd(ascii), "shuffled ASCII");

  // The same by hand, as another tool might write it (no PCL on the writing side).
  const fs::path hand = tmp / "hand.pcd";
  write_text(hand,
             "# .PCD v0.7 - written by another tool\n"
             "VERSION 0.7\n"
             "FIELDS instance label ring z y x power doppler rcs\n"
             "SIZE 2 2 2 4 4 4 4 4 4\n"
             "TYPE U U U F F F F F F\n"
             "COUNT 1 1 1 1 1 1 1 1 1\n"
             "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n"
             "4 1 9 2 -3 6 21.5 -1.25 0.5\n");
  const auto got = read_radar_pcd(hand);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].x_m, 6.0f);
  EXPECT_EQ(got[0].y_m, -3.0f);
  EXPECT_EQ(got[0].z_m, 2.0f);
  EXPECT_EQ(got[0].power_db, 21.5f);
  EXPECT_EQ(got[0].doppler_mps, -1.25f);
  EXPECT_EQ(got[0].rcs_dbsm, 0.5f);
  EXPECT_EQ(got[0].label, 1);
  EXPECT_EQ(got[0].instance, 4);
  // Missing range, azimuth and elevation are computed from x, y, z.
  EXPECT_EQ(got[0].range_m, 7.0f);
  EXPECT_EQ(got[0].azimuth_rad, static_cast<float>(std::atan2(-3.0, 6.0)));
  EXPECT_EQ(got[0].elevation_rad, static_cast<float>(std::atan2(2.0, std::hypot(6.0, -3.0))));
}

// Expects read_radar_pcd(file) to raise InputError naming the file (and `detail`, when given).
// The read runs in a child process with at most 4 GiB of address space, so a crash or a
// runaway allocation on a hostile file fails this one check instead of the test program or
// the machine.
void expect_input_error(const fs::path& file, const std::string& detail = "") {
  enum : int { kOk = 0, kNoFileName = 10, kNoDetail = 11, kOtherException = 20, kUnknownException = 21, kNoError = 30 };
  std::fflush(nullptr);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0) << "fork failed";
  if (pid == 0) {
    limit_address_space(rlim_t{4} << 30);
    int code = kOk;
    try {
      const auto points = read_radar_pcd(file);
      std::fprintf(stderr, "read %zu points\n", points.size());
      code = kNoError;
    } catch (const InputError& e) {
      std::fprintf(stderr, "InputError: %s\n", e.what());
      if (std::string(e.what()).find(file.string()) == std::string::npos || e.file() != file.string()) {
        code = kNoFileName;
      } else if (!detail.empty() && std::string(e.what()).find(detail) == std::string::npos) {
        code = kNoDetail;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", typeid(e).name(), e.what());
      code = kOtherException;
    } catch (...) {
      code = kUnknownException;
    }
    std::fflush(nullptr);
    _exit(code);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  const std::string name = file.filename().string();
  if (WIFSIGNALED(status)) {
    ADD_FAILURE() << name << ": read_radar_pcd crashed (signal " << WTERMSIG(status) << ", " << strsignal(WTERMSIG(status))
                  << ") instead of raising InputError";
    return;
  }
  ASSERT_TRUE(WIFEXITED(status));
  switch (WEXITSTATUS(status)) {
    case kOk: break;
    case kNoFileName: ADD_FAILURE() << name << ": the InputError does not name the file (see stderr)"; break;
    case kNoDetail: ADD_FAILURE() << name << ": the InputError does not mention '" << detail << "' (see stderr)"; break;
    case kOtherException: ADD_FAILURE() << name << ": raised another exception instead of InputError (see stderr)"; break;
    case kNoError: ADD_FAILURE() << name << ": was read as a valid point cloud instead of raising InputError"; break;
    default: ADD_FAILURE() << name << ": unexpected child status " << WEXITSTATUS(status);
  }
}

const char* const kHeaderNoZ =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y range power\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
    "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3 4\n5 6 7 8\n";

TEST(RadarPcd, FileWithoutZIsAnInputError) {
  TempDir tmp;
  const fs::path file = tmp / "no_z.pcd";
  write_text(file, kHeaderNoZ);
  expect_input_error(file, "'z'");
}

TEST(RadarPcd, GarbageBytesAreAnInputError) {
  TempDir tmp;
  std::string garbage;
  std::uint32_t state = 12345;
  for (int i = 0; i < 5000; ++i) {
    state = state * 1664525u + 1013904223u;
    garbage.push_back(static_cast<char>(state >> 24));
  }
  const fs::path file = tmp / "garbage.pcd";
  write_text(file, garbage);
  expect_input_error(file);
}

TEST(RadarPcd, EmptyFileIsAnInputError) {
  TempDir tmp;
  const fs::path file = tmp / "empty.pcd";
  write_text(file, "");
  expect_input_error(file);
}

TEST(RadarPcd, MissingFileIsAnInputError) {
  TempDir tmp;
  expect_input_error(tmp / "missing.pcd", "no such file");
}

// A binary file cut short: by a few points, and by most of its data.
TEST(RadarPcd, TruncatedBinaryIsAnInputError) {
  TempDir tmp;
  const fs::path good = tmp / "good.pcd";
  write_radar_pcd(good, varied_points(), PcdEncoding::kBinary);
  const std::string bytes = read_bytes(good);
  // PCL pads binary files with zeros past the data, so cut relative to where the data ends.
  const std::string data_line = "\nDATA binary\n";
  const size_t data_start = bytes.find(data_line);
  ASSERT_NE(data_start, std::string::npos);
  const size_t data_end = data_start + data_line.size() + varied_points().size() * sizeof(RadarPoint);
  ASSERT_LE(data_end, bytes.size());
  const fs::path file = tmp / "truncated.pcd";
  write_text(file, bytes.substr(0, data_end - 100));  // the last two and a half points are gone
  expect_input_error(file);
}

TEST(RadarPcd, BinaryCutToAFractionIsAnInputError) {
  TempDir tmp;
  std::vector<RadarPoint> many;
  while (many.size() < 4000) {
    for (const auto& p : varied_points()) many.push_back(p);
  }
  const fs::path good = tmp / "good.pcd";
  write_radar_pcd(good, many, PcdEncoding::kBinary);
  const std::string bytes = read_bytes(good);
  const fs::path file = tmp / "cut.pcd";
  write_text(file, bytes.substr(0, bytes.size() / 8));
  expect_input_error(file);
}

TEST(RadarPcd, HeaderPromisingMorePointsThanDataIsAnInputError) {
  TempDir tmp;
  const fs::path file = tmp / "short_ascii.pcd";
  write_text(file,
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 1000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1000\nDATA ascii\n1 2 3\n");
  expect_input_error(file);
}

TEST(RadarPcd, CompressedGarbageIsAnInputError) {
  TempDir tmp;
  const fs::path file = tmp / "compressed.pcd";
  std::string text =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 100\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA binary_compressed\n";
  const std::uint32_t sizes[2] = {64, 1200};  // compressed, uncompressed
  text.append(reinterpret_cast<const char*>(sizes), sizeof sizes);
  for (int i = 0; i < 64; ++i) text.push_back(static_cast<char>(0xA5 ^ (i * 37)));
  write_text(file, text);
  expect_input_error(file);
}

TEST(RadarPcd, AsciiWithNonNumericValueIsAnInputError) {
  TempDir tmp;
  const fs::path file = tmp / "words.pcd";
  write_text(file,
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 five 6\n");
  expect_input_error(file);
}

TEST(RadarPcd, AsciiWithTooFewValuesIsAnInputError) {
  TempDir tmp;
  const fs::path file = tmp / "short_line.pcd";
  write_text(file,
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n4 5\n");
  expect_input_error(file);
}

TEST(RadarPcd, HeaderWithMismatchedFieldListsIsAnInputError) {
  TempDir tmp;
  const fs::path file = tmp / "mismatch.pcd";
  write_text(file,
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expect_input_error(file);
}

TEST(RadarPcd, HugePointCountWithoutDataIsAnInputError) {
  TempDir tmp;
  const fs::path file = tmp / "huge.pcd";
  write_text(file,
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
             "WIDTH 4000000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4000000000\nDATA binary\n"
             "0123456789ab");
  expect_input_error(file);
}

TEST(RadarPcd, HeaderWithoutDataLineIsAnInputError) {
  TempDir tmp;
  const fs::path no_data = tmp / "no_data_line.pcd";
  write_text(no_data,
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n");
  expect_input_error(no_data);
  const fs::path cut_header = tmp / "cut_header.pcd";
  write_text(cut_header, "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\n");
  expect_input_error(cut_header);
}

}  // namespace
}  // namespace radar4d::testing
