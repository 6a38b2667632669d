// Panels and layouts on a small known frame: exact pixels where they are known (the camera
// image, thermal greys, a radar disc's color, the mask), boxes in their instance color in every
// panel, strip geometry, and byte-identical renders.
#include <gtest/gtest.h>

#include "core/thermal_display.hpp"
#include "render/image_ops.hpp"
#include "render/layouts.hpp"
#include "render/panels.hpp"
#include "render/projection.hpp"
#include "tests/render/render_fixtures.hpp"

namespace radar4d::render {
namespace {

using radar4d::testing::small_frame;

PanelRenderer& renderer() {
  static PanelRenderer instance;
  return instance;
}

PanelOptions plain(int w = 0, int h = 0) {
  PanelOptions o;
  o.width_px = w;
  o.height_px = h;
  o.boxes = false;
  o.colorbar = false;
  return o;
}

bool equal(const cv::Mat3b& a, const cv::Mat3b& b) { return a.size() == b.size() && cv::norm(a, b, cv::NORM_INF) == 0.0; }

int count_color(const cv::Mat3b& image, Rgb8 color) {
  int n = 0;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) n += image(v, u) == color.bgr();
  }
  return n;
}

TEST(Panels, CameraPanelIsTheCameraImageAndBoxesTheProjectedRectangle) {
  const FrameData f = small_frame();
  EXPECT_TRUE(equal(renderer().camera_panel(f, plain()), to_bgr(f.camera)));

  PanelOptions boxed = plain();
  boxed.boxes = true;
  const cv::Mat3b panel = renderer().camera_panel(f, boxed);
  const auto rect = project_box(f.people[0].min_world_m, f.people[0].max_world_m,
                                f.optical_from_world(f.calibration.camera), f.calibration.camera.intrinsics);
  ASSERT_TRUE(rect);
  const cv::Vec3b box = instance_color(1).bgr();
  EXPECT_EQ(panel(rect->y, rect->x), box);
  EXPECT_EQ(panel(rect->y + rect->height - 1, rect->x + rect->width - 1), box);
  EXPECT_EQ(panel(rect->y + rect->height / 2, rect->x + rect->width / 2), to_bgr(f.camera)(rect->y + rect->height / 2, rect->x + rect->width / 2));
}

TEST(Panels, ThermalPanelShowsTheFixedSpanWhiteHot) {
  const FrameData f = small_frame();
  const cv::Mat3b panel = renderer().thermal_panel(f, plain(40, 32));
  // The fixture's kelvin are floats: 309.15f and 288.15f.
  const std::uint8_t warm = thermal_display_grey(static_cast<double>(309.15f) - kZeroCelsiusK);
  const std::uint8_t cold = thermal_display_grey(static_cast<double>(288.15f) - kZeroCelsiusK);
  EXPECT_EQ(panel(15, 19), cv::Vec3b(warm, warm, warm));
  EXPECT_EQ(panel(2, 2), cv::Vec3b(cold, cold, cold));

  PanelOptions inferno = plain(40, 32);
  inferno.thermal_style = ThermalStyle::kInferno;
  EXPECT_EQ(renderer().thermal_panel(f, inferno)(15, 19), map_color(Colormap::kInferno, warm / 255.0).bgr());
}

TEST(Panels, RadarDiscsAreColoredOnTheirPixelAndPointsBehindTheCameraAreDropped) {
  FrameData f = small_frame();
  // Point 0 (10, 0, 0) lands on the principal point (31.5, 23.5), drawn last (nearest of the two
  // on the axis), radius clamp(40 / 10, 2, 6) = 4.
  const cv::Mat3b power = renderer().radar_panel(f, plain());
  EXPECT_EQ(power(23, 31), power_scale()(35.0).bgr());
  EXPECT_EQ(power(24, 32), power_scale()(35.0).bgr());
  EXPECT_EQ(power(23, 35), (cv::Vec3b{20, 20, 20}));  // the rim: distance 3.54 in (3, 4]

  PanelOptions doppler = plain();
  doppler.coloring = RadarColoring::kDoppler;
  EXPECT_EQ(renderer().radar_panel(f, doppler)(23, 31), (cv::Vec3b{247, 247, 247}));

  FrameData without_behind = f;
  without_behind.radar_points.pop_back();  // the point 4 m behind
  EXPECT_TRUE(equal(renderer().radar_panel(without_behind, plain()), power));

  // The colorbar draws the scale's top color at the top of the bar.
  PanelOptions bar = plain(320, 240);
  bar.colorbar = true;
  EXPECT_GT(count_color(renderer().radar_panel(f, bar), map_color(Colormap::kViridis, 1.0)), 0);
}

TEST(Panels, MasksArePersonWhiteOnBlackOrAnOverlay) {
  FrameData f = small_frame();
  const cv::Mat3b truth = renderer().mask_panel(f, plain(40, 32), MaskSource::kGroundTruth);
  for (int v = 0; v < 32; ++v) {
    for (int u = 0; u < 40; ++u) {
      const std::uint8_t expected = f.labels.at(u, v) ? 255 : 0;
      ASSERT_EQ(truth(v, u), cv::Vec3b(expected, expected, expected)) << u << ", " << v;
    }
  }
  EXPECT_THROW(renderer().mask_panel(f, plain(), MaskSource::kPrediction), std::invalid_argument);

  f.mask_pred = cv::Mat1b(16, 16, std::uint8_t{0});
  (*f.mask_pred)(cv::Rect(0, 0, 8, 16)).setTo(255);
  const cv::Mat3b predicted = renderer().mask_panel(f, plain(40, 32), MaskSource::kPrediction);
  EXPECT_EQ(predicted(10, 5), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(predicted(10, 30), cv::Vec3b(0, 0, 0));

  PanelOptions overlay = plain();
  overlay.mask_style = MaskStyle::kOverlay;
  const cv::Mat3b over = renderer().mask_panel(f, overlay, MaskSource::kGroundTruth);
  EXPECT_EQ(over.size(), cv::Size(64, 48));
  EXPECT_NE(over(23, 31), to_bgr(f.camera)(23, 31));  // the person, tinted
  EXPECT_EQ(over(2, 2), to_bgr(f.camera)(2, 2));
}

TEST(Layouts, Figure1HasFourPanelsInARowOrASquare) {
  const FrameData f = small_frame();
  LayoutOptions layout;
  layout.panel = plain();
  layout.captions = false;
  const cv::Mat3b row = figure1_strip(renderer(), f, layout);
  const int g = layout.gap_px;
  EXPECT_EQ(row.size(), cv::Size(4 * 64 + 5 * g, 48 + 2 * g));
  EXPECT_TRUE(equal(row(cv::Rect(g, g, 64, 48)), renderer().camera_panel(f, plain())));
  EXPECT_TRUE(equal(row(cv::Rect(g + 2 * (64 + g), g, 64, 48)), renderer().radar_panel(f, plain())));

  layout.arrangement = Figure1Arrangement::kTwoByTwo;
  EXPECT_EQ(figure1_strip(renderer(), f, layout).size(), cv::Size(2 * 64 + 3 * g, 2 * 48 + 3 * g));

  layout.arrangement = Figure1Arrangement::kRow;
  layout.captions = true;
  const cv::Mat3b captioned = figure1_strip(renderer(), f, layout);
  EXPECT_EQ(captioned.cols, row.cols);
  EXPECT_GT(captioned.rows, row.rows);
}

TEST(Layouts, GridHasAColumnPerFrameAndARowPerModality) {
  std::vector<FrameData> frames(3, small_frame());
  LayoutOptions layout;
  layout.panel = plain();
  layout.captions = false;
  const int g = layout.gap_px;
  EXPECT_EQ(grid_strip(renderer(), frames, layout).size(), cv::Size(3 * 64 + 4 * g, 3 * 48 + 4 * g));
  layout.radar_row = true;
  layout.ground_truth_row = true;  // no predictions: the prediction row is the ground truth already
  EXPECT_EQ(grid_strip(renderer(), frames, layout).size(), cv::Size(3 * 64 + 4 * g, 4 * 48 + 5 * g));
  frames[1].mask_pred = cv::Mat1b(8, 8, std::uint8_t{255});
  EXPECT_EQ(grid_strip(renderer(), frames, layout).size(), cv::Size(3 * 64 + 4 * g, 5 * 48 + 6 * g));
  EXPECT_THROW(grid_strip(renderer(), {}, layout), std::invalid_argument);
}

TEST(Layouts, APersonHasOneColorInEveryPanelOfAColumn) {
  LayoutOptions layout;
  layout.captions = false;
  PanelOptions boxed = plain(128, 96);
  boxed.boxes = true;
  layout.panel = boxed;
  const FrameData f = small_frame();
  const cv::Mat3b grid = grid_strip(renderer(), {f}, layout);
  const int g = layout.gap_px;
  for (int row = 0; row < 3; ++row) {
    const cv::Mat3b panel = grid(cv::Rect(g, g + row * (96 + g), 128, 96)).clone();
    EXPECT_GT(count_color(panel, instance_color(1)), 20) << "row " << row;
  }
}

TEST(Layouts, CaptionsComeFromTheSceneTags) {
  FrameData f = small_frame();
  EXPECT_EQ(scenario_caption(f), "Mine - Ego-motion - Clear");
  f.scene_tags = {{"environment", "carwash"}, {"visibility", "spray"}, {"action", "walk"}};
  EXPECT_EQ(scenario_caption(f), "Car wash - Spray");
  f.scene_tags.clear();
  EXPECT_EQ(scenario_caption(f), "fixture");
}

TEST(Layouts, RendersAreByteIdenticalAcrossCallsAndRenderers) {
  const FrameData f = small_frame();
  LayoutOptions layout;
  PanelOptions options;
  options.width_px = 160;
  layout.panel = options;
  const cv::Mat3b a = figure1_strip(renderer(), f, layout);
  const cv::Mat3b b = figure1_strip(renderer(), f, layout);
  EXPECT_TRUE(equal(a, b));
  PanelRenderer other(options);
  EXPECT_TRUE(equal(figure1_strip(other, f, LayoutOptions{}), a));  // unset panel options: the renderer's
  // A renderer replaced by a new one (the new made before the old is destroyed) still draws.
  auto first = std::make_unique<PanelRenderer>(options);
  (void)first->camera_panel(f);
  auto second = std::make_unique<PanelRenderer>(options);
  first.reset();
  EXPECT_TRUE(equal(figure1_strip(*second, f, LayoutOptions{}), a));
  EXPECT_TRUE(equal(figure1_strip(other, f, LayoutOptions{}), a));
}

}  // namespace
}  // namespace radar4d::render
