// `radar4d simulate` writes camera.png and thermal.png in every frame folder, at the cameras'
// resolutions, readable by infer/io/image_png; the people are warm in thermal.png where
// labels.png has them; frame.json lists the people (id, kind, action, world box) and the scene
// tags.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

#include "core/frame_naming.hpp"
#include "core/image.hpp"
#include "core/label_image.hpp"
#include "infer/io/image_png.hpp"
#include "infer/io/label_png.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

const fs::path kYard = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "yard_demo.yaml";

TEST(SimulateImages, EveryFrameHasACameraAndAThermalImageAndFrameJsonListsThePeople) {
  TempDir tmp;
  const CommandResult r = run_radar4d("simulate " + quote(kYard) + " --frames 2 --out " + quote(tmp / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int frame = 0; frame < 2; ++frame) {
    const fs::path folder = tmp / "out" / "frames" / frame_folder_name(frame);
    const auto json = nlohmann::json::parse(read_text(folder / "frame.json"));
    const Rgb8Image camera = infer::read_rgb8_png(folder / "camera.png");
    const TemperatureImage thermal = infer::read_temperature_png(folder / "thermal.png");
    const LabelImage labels = infer::read_label_png(folder / "labels.png");
    EXPECT_EQ(camera.width_px, json["calibration"]["camera"]["intrinsics"]["width_px"]);
    EXPECT_EQ(camera.height_px, json["calibration"]["camera"]["intrinsics"]["height_px"]);
    EXPECT_EQ(thermal.width_px, json["calibration"]["thermal"]["intrinsics"]["width_px"]);
    EXPECT_EQ(thermal.height_px, json["calibration"]["thermal"]["intrinsics"]["height_px"]);

    // The yard: two people and a dummy, in the scene's order.
    const auto& people = json["people"];
    ASSERT_EQ(people.size(), 3u);
    const char* kinds[] = {"person", "person", "dummy"};
    const char* actions[] = {"stand", "walk", "stand"};
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(people[i]["instance"], i + 1);
      EXPECT_EQ(people[i]["kind"], kinds[i]);
      EXPECT_EQ(people[i]["action"], actions[i]);
      const auto& box = people[i]["box_world_m"];
      for (int axis = 0; axis < 3; ++axis) EXPECT_LT(box["min"][axis].get<double>(), box["max"][axis].get<double>());
      EXPECT_NEAR(box["min"][2].get<double>(), 0.0, 0.1) << "people stand on the ground";
    }
    EXPECT_EQ(json["scene_tags"],
              nlohmann::json({{"action", "mixed"}, {"environment", "yard"}, {"motion", "ego-motion"}, {"visibility", "clear"}}));

    // People (clothing 28 °C, skin 34 °C) are warmer than the 15 °C yard; the dummy is at ambient
    // and the sky is cold.
    double person_sum = 0, other_sum = 0;
    long person_count = 0, other_count = 0;
    for (int v = 0; v < labels.height_px; ++v) {
      for (int u = 0; u < labels.width_px; ++u) {
        const std::uint16_t id = labels.at(u, v);
        if (id == 1 || id == 2) {
          person_sum += thermal.at(u, v), ++person_count;
        } else if (id == 0) {
          other_sum += thermal.at(u, v), ++other_count;
        }
      }
    }
    ASSERT_GT(person_count, 1000);
    EXPECT_GT(person_sum / person_count, 273.15 + 24.0);
    EXPECT_LT(other_sum / other_count, 273.15 + 15.5);
  }
}

}  // namespace
}  // namespace radar4d::testing
