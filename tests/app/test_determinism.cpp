// Same scene and seed give byte-identical outputs, on one thread or many, run after run; a
// different seed gives different radar output (so the comparison can fail).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

const fs::path kScene = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "yard_demo.yaml";
// Sanitized (RADAR4D_SANITIZE), where a frame of this scene takes about 2 s, three frames: the
// same paths (the first frame, and frames that follow one) for memory errors; the main build
// compares six.
#ifdef RADAR4D_SANITIZED_TESTS
constexpr int kFrames = 3;
#else
constexpr int kFrames = 6;
#endif

void simulate(const fs::path& out, const std::string& flags) {
  const CommandResult r = run_radar4d("simulate " + quote(kScene) + " --out " + quote(out) + " --frames " + std::to_string(kFrames) + " " + flags);
  ASSERT_EQ(r.exit_code, 0) << "flags: " << flags << "\n" << r.err;
}

// POINTS from a PCD header (text before the binary data).
long pcd_points(const std::string& bytes) {
  const auto at = bytes.find("\nPOINTS ");
  if (at == std::string::npos) return -1;
  return std::stol(bytes.substr(at + 8, bytes.find('\n', at + 8) - at - 8));
}

TEST(Determinism, ThreadCountAndRepeatGiveIdenticalBytes) {
  TempDir tmp;
  simulate(tmp / "t1", "--threads 1");
  simulate(tmp / "t2a", "--threads 2");
  simulate(tmp / "t2b", "--threads 2");

  const auto t1 = read_tree(tmp / "t1");
  const auto t2a = read_tree(tmp / "t2a");
  const auto t2b = read_tree(tmp / "t2b");

  // The expected layout: a folder per frame, each with radar.pcd, camera.png, thermal.png,
  // labels.png and frame.json, and scene.yaml and calibration.yaml.
  ASSERT_EQ(t1.size(), kFrames * 5u + 2);
  EXPECT_TRUE(t1.count("scene.yaml"));
  EXPECT_TRUE(t1.count("calibration.yaml"));
  long total_points = 0;
  for (int f = 0; f < kFrames; ++f) {
    char folder[32];
    std::snprintf(folder, sizeof folder, "frames/%06d/", f);
    ASSERT_TRUE(t1.count(std::string(folder) + "radar.pcd")) << folder;
    ASSERT_TRUE(t1.count(std::string(folder) + "frame.json")) << folder;
    ASSERT_TRUE(t1.count(std::string(folder) + "labels.png")) << folder;
    ASSERT_TRUE(t1.count(std::string(folder) + "camera.png")) << folder;
    ASSERT_TRUE(t1.count(std::string(folder) + "thermal.png")) << folder;
    const long points = pcd_points(t1.at(std::string(folder) + "radar.pcd"));
    EXPECT_GT(points, 0) << folder << "radar.pcd has no points";
    total_points += std::max(points, 0L);
  }
  EXPECT_GT(total_points, 100 * kFrames / 6);

  for (const auto* other : {&t2a, &t2b}) {
    std::vector<std::string> names1, names2;
    for (const auto& [name, _] : t1) names1.push_back(name);
    for (const auto& [name, _] : *other) names2.push_back(name);
    EXPECT_EQ(names1, names2) << "the runs wrote different files";
  }
  for (const auto& [name, bytes] : t1) {
    if (!t2a.count(name) || !t2b.count(name)) continue;
    EXPECT_TRUE(bytes == t2a.at(name)) << name << " differs between --threads 1 and --threads 2";
    EXPECT_TRUE(t2a.at(name) == t2b.at(name)) << name << " differs between two --threads 2 runs";
  }
}

TEST(Determinism, SeedChangesRadarOutput) {
  TempDir tmp;
  simulate(tmp / "default", "--threads 2");
  simulate(tmp / "seed8", "--threads 2 --seed 8");
  simulate(tmp / "seed8b", "--threads 1 --seed 8");
  int differing = 0;
  for (int f = 0; f < kFrames; ++f) {
    char file[48];
    std::snprintf(file, sizeof file, "frames/%06d/radar.pcd", f);
    const std::string a = read_bytes(tmp / "default" / file);
    const std::string b = read_bytes(tmp / "seed8" / file);
    if (a != b) ++differing;
    EXPECT_TRUE(b == read_bytes(tmp / "seed8b" / file)) << file << ": --seed 8 is not reproducible";
  }
  EXPECT_EQ(differing, kFrames) << "--seed 8 must change the radar output of every frame";
  // The seed is recorded in the resolved scene.
  EXPECT_NE(read_bytes(tmp / "seed8" / "scene.yaml").find("\nseed: 8\n"), std::string::npos);
  EXPECT_NE(read_bytes(tmp / "default" / "scene.yaml").find("\nseed: 7\n"), std::string::npos);
}

}  // namespace
}  // namespace radar4d::testing
