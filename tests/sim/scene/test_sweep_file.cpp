// Sweep files (sim/scene/sweep_file.hpp): the library's sweeps in scenes/stress/ load with the
// points they promise, each point's scene carries its value (values, take), a grid varies the
// first axis slowest, and bad sweeps are InputErrors naming the file and line.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.hpp"
#include "sim/scene/sweep_file.hpp"
#include "tests/support/test_support.hpp"

namespace radar4d::sim {
namespace {

namespace fs = std::filesystem;
using radar4d::testing::TempDir;

const fs::path kStress = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "stress";
const fs::path kBase = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "tent_dust_stand.yaml";

Scene point_scene(const Sweep& sweep, std::size_t p) {
  return load_scene_from_text(sweep.points[p].scene_yaml, "point", sweep.base.parent_path());
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

TEST(SweepFile, TheLibrarySweepsLoadWithTheirPoints) {
  const Sweep distance = load_sweep((kStress / "distance.yaml").string());
  ASSERT_EQ(distance.points.size(), 8u);
  EXPECT_EQ(distance.frames, 12);
  EXPECT_EQ(distance.axes[0].label, "distance_m");
  EXPECT_EQ(distance.base.filename(), "mine_smoke_stand_clear.yaml");
  EXPECT_EQ(distance.axes[0].plotted.back(), 40.0);

  const Sweep action = load_sweep((kStress / "action.yaml").string());
  ASSERT_EQ(action.points.size(), 5u);
  EXPECT_EQ(point_scene(action, 3).people[0].action, "lie");

  const Sweep speed = load_sweep((kStress / "ego_speed.yaml").string());
  ASSERT_EQ(speed.points.size(), 6u);
  EXPECT_EQ(speed.axes[0].shown[5], "5");  // shown, not the trajectory's 30 m
  EXPECT_EQ(speed.axes[0].plotted[5], 5.0);

  const Sweep density = load_sweep((kStress / "particle_density.yaml").string());
  ASSERT_EQ(density.points.size(), 5u);
  EXPECT_EQ(point_scene(density, 0).particles[0].density, 0.0);
  EXPECT_EQ(point_scene(density, 4).particles[0].density, 4.0);

  const Sweep people = load_sweep((kStress / "people_count.yaml").string());
  ASSERT_EQ(people.points.size(), 6u);
  for (std::size_t p = 0; p < 6; ++p) EXPECT_EQ(point_scene(people, p).people.size(), p + 1);
}

TEST(SweepFile, AGridVariesTheFirstAxisSlowest) {
  TempDir tmp;
  write(tmp / "grid.yaml", "version: 1\nbase: " + kBase.string() +
                               "\nvary:\n  - key: particles[0].density\n    values: [0, 2]\n"
                               "  - key: people[0].height_m\n    values: [1.6, 1.7, 1.8]\n");
  const Sweep grid = load_sweep((tmp / "grid.yaml").string());
  ASSERT_EQ(grid.points.size(), 6u);
  EXPECT_FALSE(grid.frames.has_value());
  const std::vector<std::pair<double, double>> expected = {{0, 1.6}, {0, 1.7}, {0, 1.8}, {2, 1.6}, {2, 1.7}, {2, 1.8}};
  for (std::size_t p = 0; p < 6; ++p) {
    const Scene scene = point_scene(grid, p);
    EXPECT_EQ(scene.particles[0].density, expected[p].first) << p;
    EXPECT_EQ(scene.people[0].height_m, expected[p].second) << p;
  }
}

TEST(SweepFile, BadSweepsNameTheFileAndLine) {
  TempDir tmp;
  auto message_of = [&](const std::string& body) -> std::string {
    write(tmp / "bad.yaml", body);
    try {
      load_sweep((tmp / "bad.yaml").string());
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string head = "version: 1\nbase: " + kBase.string() + "\n";
  EXPECT_NE(message_of(head + "vary:\n  - key: people[0].position_m[0]\n    values: [1]\n    colour: red\n").find("bad.yaml:6"),
            std::string::npos);
  EXPECT_NE(message_of(head + "vary:\n  - key: people[2].height_m\n    values: [1]\n").find("index 2 is outside"), std::string::npos);
  EXPECT_NE(message_of(head + "vary:\n  - key: people..height_m\n    values: [1]\n").find("not a key path"), std::string::npos);
  EXPECT_NE(message_of(head + "vary:\n  - key: people\n    take: [3]\n").find("take 3"), std::string::npos);
  EXPECT_NE(message_of(head + "vary:\n  - key: people[0].height_m\n    values: []\n").find("no values"), std::string::npos);
  EXPECT_NE(message_of(head + "vary:\n  - key: people[0].height_m\n    values: [-1]\n").find("height_m"), std::string::npos);
  EXPECT_NE(message_of("version: 1\nbase: missing.yaml\nvary: []\n").find("no such scene file"), std::string::npos);
  EXPECT_NE(message_of(head + "vary:\n  - key: people[0].height_m\n    values: [1.7]\n    shown: [1, 2]\n").find("shown"),
            std::string::npos);
}

}  // namespace
}  // namespace radar4d::sim
