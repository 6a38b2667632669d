// The paper's Fig. 1 claim on the scene library's own car wash: water spray hides the worker
// from the color and the thermal camera while the radar still sees them, and the spray's
// clutter stays near the sensor. scenes/carwash_spray_stand.yaml against its clear twin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/thermal_display.hpp"
#include "sim/camera/label_camera.hpp"
#include "sim/scene/scene_loader.hpp"
#include "sim/simulator.hpp"

namespace radar4d::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = fs::path(RADAR4D_SOURCE_DIR) / "scenes";
constexpr int kFrames = 5;

// Person minus surrounding background, in a display image given per pixel, over the pixels
// 2 px inside the person's mask and a ring 4–24 px outside its bounding box.
template <typename Value>
double contrast(const LabelImage& labels, Value value) {
  int top = labels.height_px, bottom = -1, left = labels.width_px, right = -1;
  for (int v = 0; v < labels.height_px; ++v) {
    for (int u = 0; u < labels.width_px; ++u) {
      if (labels.at(u, v) == 0) continue;
      top = std::min(top, v), bottom = std::max(bottom, v), left = std::min(left, u), right = std::max(right, u);
    }
  }
  EXPECT_GT(bottom - top, 40) << "the worker should be well inside the image";
  auto inside = [&](int u, int v) {
    for (int dv = -2; dv <= 2; ++dv) {
      for (int du = -2; du <= 2; ++du) {
        if (!labels.contains(u + du, v + dv) || labels.at(u + du, v + dv) == 0) return false;
      }
    }
    return true;
  };
  double person = 0, ring = 0;
  size_t person_n = 0, ring_n = 0;
  for (int v = std::max(0, top - 24); v <= std::min(labels.height_px - 1, bottom + 24); ++v) {
    for (int u = std::max(0, left - 24); u <= std::min(labels.width_px - 1, right + 24); ++u) {
      if (inside(u, v)) {
        person += value(u, v), ++person_n;
      } else if (labels.at(u, v) == 0 && !(u >= left - 4 && u <= right + 4 && v >= top - 4 && v <= bottom + 4)) {
        ring += value(u, v), ++ring_n;
      }
    }
  }
  EXPECT_GT(person_n, 200u);
  EXPECT_GT(ring_n, 1000u);
  return person / static_cast<double>(person_n) - ring / static_cast<double>(ring_n);
}

struct Observation {
  double camera_contrast = 0;   // levels of camera.png, RGB distance of the means
  double thermal_contrast = 0;  // grey levels of the fixed 10–40 °C display
  double person_points = 0;     // per frame
  size_t clutter_points = 0;
  size_t clutter_within_6m = 0;
};

Observation observe(const std::string& scene_file) {
  const Scene scene = load_scene((kScenes / scene_file).string());
  Simulator simulator(scene);
  Observation out;
  for (int f = 0; f < kFrames; ++f) {
    const SimulatedFrame frame = simulator.simulate(f);
    for (const RadarPoint& p : frame.radar.points) {
      if (p.label == static_cast<std::uint16_t>(PointLabel::kPerson)) out.person_points += 1.0 / kFrames;
      if (p.label == static_cast<std::uint16_t>(PointLabel::kClutter)) {
        ++out.clutter_points;
        out.clutter_within_6m += p.range_m <= 6.0;
      }
    }
    if (f != 0) continue;
    // The person's pixels in each camera's own frame (labels are not affected by particles).
    const Rgb8Image color = simulator.camera_image(frame);
    const LabelImage color_labels =
        render_person_labels(simulator.world(), simulator.calibration().camera, frame.ego.world_from_body);
    // Colour contrast: the length of (mean person − mean background) over the three channels of
    // camera.png (dark-blue overalls differ from the grey hall in hue more than in luminance).
    double squares = 0;
    for (int channel = 0; channel < 3; ++channel) {
      const double d = contrast(color_labels, [&](int u, int v) { return static_cast<double>(color.at(u, v)[channel]); });
      squares += d * d;
    }
    out.camera_contrast = std::sqrt(squares);
    const TemperatureImage thermal = simulator.thermal_image(frame);
    out.thermal_contrast = contrast(simulator.thermal_labels(frame), [&](int u, int v) {
      return static_cast<double>(thermal_display_grey(thermal.at(u, v) - kZeroCelsiusK));
    });
  }
  return out;
}

TEST(FieldConditions, CarWashSprayBlindsBothCamerasButNotTheRadar) {
  const Observation clear = observe("carwash_spray_stand_clear.yaml");
  const Observation spray = observe("carwash_spray_stand.yaml");
  const double camera_ratio = std::abs(spray.camera_contrast) / std::abs(clear.camera_contrast);
  const double thermal_ratio = std::abs(spray.thermal_contrast) / std::abs(clear.thermal_contrast);
  const double points_ratio = spray.person_points / clear.person_points;
  const double near_share = static_cast<double>(spray.clutter_within_6m) / static_cast<double>(spray.clutter_points);
  std::printf("car wash, clear -> spray: camera contrast %.1f -> %.2f (%.1f %%), thermal contrast %.1f -> %.2f (%.1f %%), "
              "person points %.1f -> %.1f per frame (%.0f %%), %zu clutter points, %.1f %% within 6 m\n",
              clear.camera_contrast, spray.camera_contrast, 100 * camera_ratio, clear.thermal_contrast,
              spray.thermal_contrast, 100 * thermal_ratio, clear.person_points, spray.person_points, 100 * points_ratio,
              spray.clutter_points, 100 * near_share);
  EXPECT_GT(std::abs(clear.camera_contrast), 10.0) << "the clear reference must show the worker";
  EXPECT_GT(std::abs(clear.thermal_contrast), 50.0);
  EXPECT_LT(camera_ratio, 0.10);
  EXPECT_LT(thermal_ratio, 0.10);
  EXPECT_GE(points_ratio, 0.80);
  EXPECT_EQ(clear.clutter_points, 0u);
  ASSERT_GT(spray.clutter_points, 100u);
  EXPECT_GE(near_share, 0.95);
}

}  // namespace
}  // namespace radar4d::sim
