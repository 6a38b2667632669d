// Reading a simulate output frame: everything comes back as written; bad input raises an
// InputError that names the file and says what is wrong.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "core/error.hpp"
#include "render/frame_folder.hpp"
#include "tests/render/render_fixtures.hpp"
#include "tests/support/test_support.hpp"

namespace radar4d::render {
namespace {

using radar4d::testing::frame_dir;
using radar4d::testing::small_frame;
using radar4d::testing::TempDir;
using radar4d::testing::write_frame_folder;
using radar4d::testing::write_text;

// The message of the InputError that `f` raises ("" when none).
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FrameFolder, ReadsWhatWasWritten) {
  TempDir dir;
  const FrameData written = small_frame();
  for (int frame = 0; frame < 3; ++frame) write_frame_folder(dir.path(), written, frame);
  EXPECT_EQ(frames_in(dir.path()), (std::vector<int>{0, 1, 2}));

  const FrameData f = read_frame(dir.path(), 2);
  EXPECT_EQ(f.frame, 2);
  EXPECT_EQ(f.folder, frame_dir(dir.path(), 2));
  EXPECT_EQ(f.scene, "fixture");
  EXPECT_EQ(f.scene_tags, written.scene_tags);
  EXPECT_EQ(f.camera.rgb, written.camera.rgb);
  EXPECT_EQ(f.labels.ids, written.labels.ids);
  ASSERT_EQ(f.thermal.kelvin.size(), written.thermal.kelvin.size());
  for (std::size_t i = 0; i < f.thermal.kelvin.size(); ++i) ASSERT_NEAR(f.thermal.kelvin[i], written.thermal.kelvin[i], 0.006);
  ASSERT_EQ(f.radar_points.size(), written.radar_points.size());
  EXPECT_EQ(f.radar_points[1].power_db, 60.0f);
  EXPECT_EQ(f.calibration.camera.intrinsics.width_px, 64);
  EXPECT_DOUBLE_EQ(f.calibration.thermal.intrinsics.fx_px, written.calibration.thermal.intrinsics.fx_px);
  EXPECT_TRUE(f.calibration.camera.optical_from_radar.isApprox(written.calibration.camera.optical_from_radar));
  ASSERT_EQ(f.people.size(), 1u);
  EXPECT_EQ(f.people[0].instance, 1);
  EXPECT_EQ(f.people[0].action, "stand");
  EXPECT_EQ(f.people[0].max_world_m, written.people[0].max_world_m);
  EXPECT_FALSE(f.mask_pred);
}

TEST(FrameFolder, TakesTheTagsFromSceneYamlWhenFrameJsonHasNone) {
  TempDir dir;
  write_frame_folder(dir.path(), small_frame(), 0, /*with_tags=*/false);
  write_text(dir / "scene.yaml", "version: 1\nname: other\ntags: {environment: forest, motion: stationary}\n");
  const FrameData f = read_frame(dir.path(), 0);
  EXPECT_EQ(f.scene, "fixture");  // frame.json's name wins
  EXPECT_EQ(f.scene_tags.at("environment"), "forest");
  EXPECT_EQ(f.scene_tags.at("motion"), "stationary");
}

TEST(FrameFolder, ReadsAPredictedMask) {
  TempDir dir;
  write_frame_folder(dir.path(), small_frame(), 0);
  cv::Mat1b mask(128, 128, std::uint8_t{0});
  mask(cv::Rect(60, 40, 8, 30)).setTo(255);
  ASSERT_TRUE(cv::imwrite((frame_dir(dir.path(), 0) / "mask_pred.png").string(), mask));
  const FrameData f = read_frame(dir.path(), 0);
  ASSERT_TRUE(f.mask_pred);
  EXPECT_EQ(cv::countNonZero(*f.mask_pred), 8 * 30);

  cv::Mat3b colour(16, 16, cv::Vec3b(1, 2, 3));
  ASSERT_TRUE(cv::imwrite((frame_dir(dir.path(), 0) / "mask_pred.png").string(), colour));
  const std::string message = input_error([&] { read_frame(dir.path(), 0); });
  EXPECT_NE(message.find("mask_pred.png"), std::string::npos) << message;
  EXPECT_NE(message.find("8-bit single-channel"), std::string::npos) << message;
}

TEST(FrameFolder, MissingFolderOrFrameNamesIt) {
  TempDir dir;
  std::string message = input_error([&] { read_frame(dir / "nowhere", 0); });
  EXPECT_NE(message.find("nowhere"), std::string::npos) << message;
  EXPECT_NE(message.find("no such folder"), std::string::npos) << message;

  message = input_error([&] { read_frame(dir.path(), 0); });
  EXPECT_NE(message.find("no frames/ folder"), std::string::npos) << message;

  for (int frame = 0; frame < 10; ++frame) std::filesystem::create_directories(frame_dir(dir.path(), frame));
  write_frame_folder(dir.path(), small_frame(), 3);
  message = input_error([&] { read_frame(dir.path(), 12); });
  EXPECT_NE(message.find(dir.path().string()), std::string::npos) << message;
  EXPECT_NE(message.find("no frame 12 (it has 0–9)"), std::string::npos) << message;
  EXPECT_EQ(describe_frames({0, 1, 2, 5, 7, 8}), "0–2, 5, 7–8");

  // A frame folder without its files names the first missing one.
  message = input_error([&] { read_frame(dir.path(), 4); });
  EXPECT_NE(message.find("frame.json"), std::string::npos) << message;
  EXPECT_NE(message.find("missing"), std::string::npos) << message;
}

TEST(FrameFolder, WrongSizedImageNamesTheFileAndBothSizes) {
  TempDir dir;
  write_frame_folder(dir.path(), small_frame(), 0);
  infer::write_rgb8_png(frame_dir(dir.path(), 0) / "camera.png", Rgb8Image(32, 24));
  std::string message = input_error([&] { read_frame(dir.path(), 0); });
  EXPECT_NE(message.find((frame_dir(dir.path(), 0) / "camera.png").string()), std::string::npos) << message;
  EXPECT_NE(message.find("camera.png is 32×24 but frame.json says 64×48"), std::string::npos) << message;

  write_frame_folder(dir.path(), small_frame(), 0);
  infer::write_temperature_png(frame_dir(dir.path(), 0) / "thermal.png", TemperatureImage(64, 48, 290.0f));
  message = input_error([&] { read_frame(dir.path(), 0); });
  EXPECT_NE(message.find("thermal.png is 64×48 but frame.json says 40×32"), std::string::npos) << message;
}

TEST(FrameFolder, UnreadableImagesAndBadJsonNameTheFile) {
  TempDir dir;
  write_frame_folder(dir.path(), small_frame(), 0);
  const auto folder = frame_dir(dir.path(), 0);
  write_text(folder / "camera.png", "not a png");
  std::string message = input_error([&] { read_frame(dir.path(), 0); });
  EXPECT_NE(message.find("camera.png"), std::string::npos) << message;

  write_frame_folder(dir.path(), small_frame(), 0);
  write_text(folder / "frame.json", "{\n  \"frame\": 0,\n  oops\n}\n");
  message = input_error([&] { read_frame(dir.path(), 0); });
  EXPECT_NE(message.find("frame.json:3"), std::string::npos) << message;

  write_text(folder / "frame.json", "{\"frame\": 0}");
  message = input_error([&] { read_frame(dir.path(), 0); });
  EXPECT_NE(message.find("frame.json"), std::string::npos) << message;
  EXPECT_NE(message.find("calibration.thermal.intrinsics.width_px: missing"), std::string::npos) << message;
}

}  // namespace
}  // namespace radar4d::render
