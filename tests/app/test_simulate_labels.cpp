// `radar4d simulate` writes labels.png in every frame folder: a 16-bit single-channel PNG at the
// thermal camera's resolution that the label reader accepts, holding the people's ids, and
// read the same by an independent reader (tests/infer/read_png16.py, Python standard library).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "core/frame_naming.hpp"
#include "core/error.hpp"
#include "core/label_image.hpp"
#include "infer/io/label_png.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

const fs::path kYard = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "yard_demo.yaml";

std::map<std::uint16_t, long> histogram(const LabelImage& labels) {
  std::map<std::uint16_t, long> counts;
  for (const auto id : labels.ids) ++counts[id];
  return counts;
}

TEST(SimulateLabels, EveryFrameHasALabelImageOfThePeopleAtTheThermalResolution) {
  TempDir tmp;
  const CommandResult r = run_radar4d("simulate " + quote(kYard) + " --frames 3 --out " + quote(tmp / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::uint16_t> seen_ids;
  for (int frame = 0; frame < 3; ++frame) {
    const fs::path file = tmp / "out" / "frames" / frame_folder_name(frame) / "labels.png";
    ASSERT_TRUE(fs::exists(file)) << file;
    const LabelImage labels = infer::read_label_png(file);
    EXPECT_EQ(labels.width_px, 640);
    EXPECT_EQ(labels.height_px, 512);
    for (const auto& [id, count] : histogram(labels)) {
      EXPECT_LE(id, 3) << "the yard has three people (ids 1..3)";
      if (id != 0) {
        seen_ids.insert(id);
        EXPECT_GT(count, 100) << "person " << id << " in frame " << frame;
      }
    }
  }
  // All three stand in the thermal camera's 45° view of the yard.
  EXPECT_EQ(seen_ids, (std::set<std::uint16_t>{1, 2, 3}));

  // The independent reader sees the same values.
  const fs::path first = tmp / "out" / "frames" / frame_folder_name(0) / "labels.png";
  const fs::path script = fs::path(RADAR4D_SOURCE_DIR) / "tests" / "infer" / "read_png16.py";
  const CommandResult py = run_command(std::string(RADAR4D_PYTHON) + " " + quote(script) + " " + quote(first) + " --histogram");
  ASSERT_EQ(py.exit_code, 0) << py.err;
  std::string expected = "640 512 16 0\n";
  for (const auto& [id, count] : histogram(infer::read_label_png(first))) {
    expected += std::to_string(id) + " " + std::to_string(count) + "\n";
  }
  EXPECT_EQ(py.out, expected);
}

TEST(SimulateLabels, TheImageFollowsTheScenesThermalResolution) {
  TempDir tmp;
  write_text(tmp / "small.yaml",
             "version: 1\nname: small_thermal\nseed: 3\nframes: 2\nframe_rate_hz: 10\n"
             "world:\n  - {mesh: assets/primitives/plane.obj, material: ground, transform: {scale: [40, 40, 1]}}\n"
             "sensors:\n  thermal: {width_px: 320, height_px: 200, hfov_deg: 40, mount: {position_m: [0, 0, 1.5]}}\n"
             "people:\n  - {model: humanoid, position_m: [7, 0, 0], heading_deg: 180}\n");
  const CommandResult r = run_radar4d("simulate " + quote(tmp / "small.yaml") + " --out " + quote(tmp / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int frame = 0; frame < 2; ++frame) {
    const LabelImage labels = infer::read_label_png(tmp / "out" / "frames" / frame_folder_name(frame) / "labels.png");
    EXPECT_EQ(labels.width_px, 320);
    EXPECT_EQ(labels.height_px, 200);
    const auto counts = histogram(labels);
    EXPECT_EQ(counts.size(), 2u) << "background and the one person";
    EXPECT_GT(counts.count(1) ? counts.at(1) : 0, 500);
  }
  // No temporary names are left in the frame folders.
  for (const auto& name : list_tree(tmp / "out")) EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
}

}  // namespace
}  // namespace radar4d::testing
