// The color camera and the thermal proxy (sim/camera/camera_images.hpp) against known answers:
// Planck's band radiance against this file's own integration; a blackbody renders its own
// temperature, a low-emissivity surface the radiance mix, a grazing surface the rim formula; the
// acceptance figures of the issue (skin-to-wall contrast in the fixed display span, temporal
// noise = NETD, a fixed pattern that stays put); thread-count independence; a red plate and the
// sky in the color image; and the material colours the world hands out.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/label_image.hpp"
#include "core/thermal_display.hpp"
#include "sim/camera/camera_images.hpp"
#include "sim/camera/label_camera.hpp"
#include "sim/camera/lwir_band.hpp"
#include "sim/scene/material_colors.hpp"
#include "sim/simulator.hpp"
#include "tests/sim/sim_test_scenes.hpp"

namespace radar4d::testing {
namespace {

constexpr double kAmbientC = 15.0;
constexpr double kAmbientK = kAmbientC + 273.15;

// ---- this file's own Planck integral, to check the product's table against ----

// Midpoint rule at 0.6 nm steps (10 000 of them over 6 µm): slow, simple, independent.
double planck_band_midpoint(double temperature_k) {
  constexpr double h = 6.62607015e-34, c = 299792458.0, k = 1.380649e-23;
  constexpr int steps = 10000;
  const double step_m = (13.5e-6 - 7.5e-6) / steps;
  double sum = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double l = 7.5e-6 + (i + 0.5) * step_m;
    sum += 2.0 * h * c * c / std::pow(l, 5) / (std::exp(h * c / (l * k * temperature_k)) - 1.0);
  }
  return sum * step_m;
}

// Bisection on the midpoint integral.
double brightness_temperature_midpoint(double radiance) {
  double lo = 50.0, hi = 5000.0;
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (planck_band_midpoint(mid) < radiance ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double expected_apparent_k(double surface_k, double emissivity, double reflected_k) {
  return brightness_temperature_midpoint(emissivity * planck_band_midpoint(surface_k) +
                                         (1.0 - emissivity) * planck_band_midpoint(reflected_k));
}

// ---- scenes: a rig at the origin with both cameras at 1.5 m, level, looking along +x ----

struct Rig {
  int width_px = 640;
  int height_px = 512;
  double hfov_deg = 45;
  double height_m = 1.5;

  double focal_px() const { return 0.5 * width_px / std::tan(0.5 * hfov_deg * std::numbers::pi / 180.0); }
  double cx_px() const { return 0.5 * (width_px - 1); }
  double cy_px() const { return 0.5 * (height_px - 1); }
};

std::string camera_scene_yaml(const Rig& rig, const std::string& world, const std::string& people = "",
                              const std::string& materials = "") {
  std::ostringstream s;
  s << "version: 1\nname: cameras\nseed: 11\nframes: 1\nframe_rate_hz: 10\nambient_c: " << kAmbientC << "\n";
  if (!materials.empty()) s << "materials:\n" << materials;
  s << "world:\n" << world;
  const std::string camera = "{width_px: " + std::to_string(rig.width_px) + ", height_px: " +
                             std::to_string(rig.height_px) + ", hfov_deg: " + std::to_string(rig.hfov_deg) +
                             ", mount: {position_m: [0, 0, " + std::to_string(rig.height_m) + "]}}";
  s << "sensors:\n  radar: {preset: hugin-a3, mount: {position_m: [0, 0, 0]}, " << kQuietRadar << "}\n"
    << "  thermal: " << camera << "\n  camera: " << camera << "\n";
  if (!people.empty()) s << "people:\n" << people;
  return s.str();
}

const std::string kGround =
    "  - {mesh: assets/primitives/plane.obj, material: ground, transform: {position_m: [10, 0, 0], scale: [60, 60, 1]}}\n";

// A concrete wall filling the whole view, its face at x = 5 m.
const std::string kWallFillingTheView =
    "  - {mesh: assets/primitives/box.obj, material: concrete, transform: {position_m: [5.1, 0, -10], scale: [0.2, 40, "
    "20]}}\n";

struct Rendered {
  TemperatureImage thermal;
  Rgb8Image color;
  LabelImage labels;
};

// Simulates frame 0 and renders the thermal image with `options`.
TemperatureImage thermal_of(const sim::Scene& scene, const sim::ThermalOptions& options, std::uint64_t frame = 0) {
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame f = simulator.simulate(0);
  return sim::render_thermal_image(simulator.world(), simulator.calibration().thermal, f.ego.world_from_body,
                                   scene.ambient_c, simulator.seed(), frame, options);
}

double mean_of(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }

double std_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::lround(p * static_cast<double>(v.size() - 1)))];
}

// A square patch of pixels about the image centre.
template <class F>
void for_centre_patch(const Rig& rig, int half_px, F f) {
  const int u0 = rig.width_px / 2, v0 = rig.height_px / 2;
  for (int v = v0 - half_px; v < v0 + half_px; ++v) {
    for (int u = u0 - half_px; u < u0 + half_px; ++u) f(u, v);
  }
}

// ---- Planck ----

TEST(LwirBand, RadianceIsMonotoneMatchesAnIndependentIntegralAndItsInverseRoundTrips) {
  // Near 300 K the band holds about 55 W·m⁻²·sr⁻¹ (38 % of σT⁴/π): a check on the units.
  const double at_300 = sim::lwir_band_radiance(300.0);
  EXPECT_GT(at_300, 45.0);
  EXPECT_LT(at_300, 65.0);
  double previous = 0.0, worst_round_trip_k = 0.0, worst_vs_midpoint_k = 0.0;
  for (double t = 120.0; t <= 700.0; t += 0.37) {
    const double l = sim::lwir_band_radiance(t);
    EXPECT_GT(l, previous) << "not increasing at " << t << " K";
    previous = l;
    worst_round_trip_k = std::max(worst_round_trip_k, std::abs(sim::lwir_brightness_temperature(l) - t));
  }
  // The table against this file's integral, across and beyond the table: in radiance within the
  // linear interpolation's error (largest at the cold end, where the curve bends most), and in
  // temperature, what the camera reports, within 1 mK.
  for (double t : {150.0, 173.15, 213.7, 250.0, 273.15, 288.15, 300.05, 307.15, 333.33, 400.0, 449.95, 500.0, 1773.15}) {
    const double l = sim::lwir_band_radiance(t);
    EXPECT_NEAR(l / planck_band_midpoint(t), 1.0, 1e-5) << t << " K";
    EXPECT_NEAR(sim::lwir_band_radiance_integral(t) / planck_band_midpoint(t), 1.0, 1e-8) << t << " K";
    worst_vs_midpoint_k = std::max(worst_vs_midpoint_k, std::abs(brightness_temperature_midpoint(l) - t));
  }
  std::printf("Planck band: L(300 K) = %.4f W/m2/sr; worst round trip %.2e K, worst table vs integral %.2e K\n",
              at_300, worst_round_trip_k, worst_vs_midpoint_k);
  EXPECT_LE(worst_round_trip_k, 1e-3);
  EXPECT_LE(worst_vs_midpoint_k, 1e-3);
  EXPECT_EQ(sim::lwir_brightness_temperature(0.0), 0.0);
}

TEST(ThermalDisplay, FixedSpanWhiteHotLinearClampedRounded) {
  EXPECT_EQ(thermal_display_grey(10.0), 0);
  EXPECT_EQ(thermal_display_grey(-30.0), 0);
  EXPECT_EQ(thermal_display_grey(40.0), 255);
  EXPECT_EQ(thermal_display_grey(90.0), 255);
  EXPECT_EQ(thermal_display_grey(25.0), 128);  // 127.5 rounds up
  EXPECT_EQ(thermal_display_grey(34.0), 204);
  EXPECT_EQ(thermal_display_grey(15.0), 43);   // 42.5
  EXPECT_EQ(thermal_display_grey(20.0, 20.0, 30.0), 0);
  EXPECT_EQ(thermal_display_grey(std::nan("")), 0);
}

// ---- the thermal proxy, effect by effect ----

TEST(ThermalImage, ABlackbodyRendersItsOwnTemperatureAndTheSkyIsColdByTwentyKelvin) {
  TempDir dir;
  Rig rig;
  rig.width_px = 160;
  rig.height_px = 128;
  // A blackbody wall at 21.5 °C filling the lower image; nothing above it but sky.
  const std::string wall =
      "  - {mesh: assets/primitives/box.obj, material: concrete, transform: {position_m: [5.1, 0, -10], scale: [0.2, "
      "40, 11.5]}}\n";
  const sim::Scene scene = load_test_scene(
      dir, camera_scene_yaml(rig, wall, "", "  concrete: {emissivity: 1.0, temperature_c: 21.5}\n"));
  const TemperatureImage image = thermal_of(scene, sim::ThermalOptions::ideal());
  ASSERT_EQ(image.width_px, 160);
  ASSERT_EQ(image.height_px, 128);
  size_t wall_pixels = 0, sky_pixels = 0;
  for (int v = 0; v < image.height_px; ++v) {
    for (int u = 0; u < image.width_px; ++u) {
      const float t = image.at(u, v);
      // The wall's top edge (z = 1.5 m, the camera height) lies on the horizon row, v = cy.
      if (v > rig.cy_px() + 0.5) {
        ++wall_pixels;
        EXPECT_NEAR(t, 21.5 + 273.15, 1e-4) << u << ", " << v;
      } else if (v < rig.cy_px() - 0.5) {
        ++sky_pixels;
        EXPECT_NEAR(t, kAmbientK - 20.0, 1e-4) << u << ", " << v;
      }
    }
  }
  EXPECT_GT(wall_pixels, 5000u);
  EXPECT_GT(sky_pixels, 5000u);

  // Blur alone keeps a flat field flat.
  sim::ThermalOptions blurred = sim::ThermalOptions::ideal();
  blurred.blur_sigma_px = 0.7;
  const TemperatureImage soft = thermal_of(scene, blurred);
  EXPECT_NEAR(soft.at(80, 120), 21.5 + 273.15, 1e-4);
  EXPECT_NEAR(soft.at(80, 5), kAmbientK - 20.0, 1e-4);
  // ... and spreads the horizon edge over a few rows only.
  EXPECT_NEAR(soft.at(80, 60), kAmbientK - 20.0, 0.05);
  EXPECT_NEAR(soft.at(80, 68), 21.5 + 273.15, 0.05);
}

TEST(ThermalImage, ALowEmissivitySurfaceShowsTheRadianceMixTowardTheReflectedAmbient) {
  TempDir dir;
  Rig rig;
  rig.width_px = 160;
  rig.height_px = 128;
  // Metal (ε = 0.1) heated to 60 °C fills the view: it shows mostly the ambient it reflects.
  const std::string metal_wall =
      "  - {mesh: assets/primitives/box.obj, material: metal, transform: {position_m: [5.1, 0, -10], scale: [0.2, 40, "
      "20]}}\n";
  const sim::Scene scene = load_test_scene(dir, camera_scene_yaml(rig, metal_wall, "", "  metal: {temperature_c: 60}\n"));
  const TemperatureImage image = thermal_of(scene, sim::ThermalOptions::ideal());
  const double expected = expected_apparent_k(60.0 + 273.15, 0.1, kAmbientK);
  std::printf("metal at 60 C, e = 0.1, ambient 15 C: apparent %.4f C (expected %.4f C)\n", image.at(80, 64) - 273.15,
              expected - 273.15);
  EXPECT_NEAR(sim::apparent_temperature_k(60.0 + 273.15, 0.1, kAmbientK), expected, 2e-3);
  for (int v = 0; v < image.height_px; v += 7) {
    for (int u = 0; u < image.width_px; u += 5) EXPECT_NEAR(image.at(u, v), expected, 2e-3) << u << ", " << v;
  }
  // Far nearer the reflected 15 °C than the 60 °C surface, as a mirror-like surface is.
  EXPECT_LT(expected - kAmbientK, 0.25 * 45.0);
  EXPECT_GT(expected - kAmbientK, 0.1 * 45.0);
}

TEST(ThermalImage, GrazingSurfacesShowDarkerRimsByTheEmissivityFallOff) {
  TempDir dir;
  Rig rig;
  rig.width_px = 160;
  rig.height_px = 128;
  // A 40 °C plate turned 80° away from the view: at the centre pixel the view meets it at 80°.
  write_text(dir / "plate.obj", plate_obj(20.0, 20.0, "concrete"));
  const std::string plate =
      "  - {mesh: plate.obj, material: concrete, transform: {position_m: [6, 0, 1.5], rpy_deg: [0, 0, 80]}}\n";
  const sim::Scene scene = load_test_scene(dir, camera_scene_yaml(rig, plate, "", "  concrete: {temperature_c: 40}\n"));
  sim::ThermalOptions rims = sim::ThermalOptions::ideal();
  rims.rim_strength = 0.4;
  const double t_rim = thermal_of(scene, rims).at(80, 64);  // the pixel whose ray is nearest the axis
  const double t_plain = thermal_of(scene, sim::ThermalOptions::ideal()).at(80, 64);
  // The centre pixel's ray, from the product's own pixel geometry (cx = 79.5, cy = 63.5).
  const double f = rig.focal_px();
  const Eigen::Vector3d d = Eigen::Vector3d(f, -(80 - rig.cx_px()), -(64 - rig.cy_px())).normalized();
  const double angle = 80.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d normal(-std::cos(angle), -std::sin(angle), 0.0);
  const double cos_view = std::abs(normal.dot(d));
  const double emissivity = 0.95 * (1.0 - 0.4 * std::pow(1.0 - cos_view, 4));
  std::printf("rim at %.1f deg: e %.4f -> %.4f, %.3f C instead of %.3f C\n", std::acos(cos_view) * 180 / std::numbers::pi,
              0.95, emissivity, t_rim - 273.15, t_plain - 273.15);
  EXPECT_NEAR(t_plain, expected_apparent_k(40.0 + 273.15, 0.95, kAmbientK), 2e-3);
  EXPECT_NEAR(t_rim, expected_apparent_k(40.0 + 273.15, emissivity, kAmbientK), 2e-3);
  EXPECT_LT(t_rim, t_plain - 2.0);
}

// ---- acceptance ----

TEST(ThermalImage, AcceptanceSkinStandsOutOfAFifteenDegreeWallByOverAHundredGreyLevels) {
  TempDir dir;
  const Rig rig;  // 640×512, 45°
  const std::string world =
      kGround + "  - {mesh: assets/primitives/box.obj, material: concrete, transform: {position_m: [8.1, 0, 0], scale: "
                "[0.2, 20, 6]}}\n";
  const sim::Scene scene = load_test_scene(
      dir, camera_scene_yaml(rig, world, "  - {model: humanoid, height_m: 1.78, position_m: [4, 0, 0], heading_deg: 180}\n"));
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame frame = simulator.simulate(0);
  const TemperatureImage thermal = simulator.thermal_image(frame);  // default blur and noise
  const LabelImage labels = simulator.thermal_labels(frame);

  // What each pixel centre sees, to pick skin and wall pixels.
  const auto& camera = simulator.calibration().thermal;
  const Eigen::Isometry3d world_from_optical = frame.ego.world_from_body * camera.body_from_optical();
  std::vector<sim::Ray> rays;
  for (int v = 0; v < rig.height_px; ++v) {
    for (int u = 0; u < rig.width_px; ++u) rays.push_back(sim::pixel_centre_ray(camera.intrinsics, world_from_optical, u, v));
  }
  std::vector<sim::RayHit> hits(rays.size());
  simulator.world().caster().intersect(rays, hits);
  const auto material_at = [&](int u, int v) -> std::string {
    const sim::RayHit& hit = hits[static_cast<size_t>(v) * static_cast<size_t>(rig.width_px) + static_cast<size_t>(u)];
    return hit.hit() ? simulator.world().surface(hit).material->name : "";
  };

  // The face: the person's pixels in the top 12 % of its mask, 2 px inside the mask (clear of the
  // blurred silhouette and the rims), whose centre ray hits skin.
  int top = rig.height_px, bottom = -1, left = rig.width_px, right = -1;
  for (int v = 0; v < rig.height_px; ++v) {
    for (int u = 0; u < rig.width_px; ++u) {
      if (labels.at(u, v) != 1) continue;
      top = std::min(top, v), bottom = std::max(bottom, v), left = std::min(left, u), right = std::max(right, u);
    }
  }
  ASSERT_GT(bottom - top, 200) << "the person should stand tall in the image";
  const auto inside_mask = [&](int u, int v, int margin) {
    for (int dv = -margin; dv <= margin; ++dv) {
      for (int du = -margin; du <= margin; ++du) {
        if (!labels.contains(u + du, v + dv) || labels.at(u + du, v + dv) != 1) return false;
      }
    }
    return true;
  };
  std::vector<double> face, wall;
  for (int v = top; v <= top + (bottom - top) * 12 / 100; ++v) {
    for (int u = left; u <= right; ++u) {
      if (inside_mask(u, v, 2) && material_at(u, v) == "skin") face.push_back(thermal_display_grey(thermal.at(u, v) - 273.15));
    }
  }
  // The wall: concrete pixels clear of the person's box by 4 px.
  for (int v = 0; v < rig.height_px; ++v) {
    for (int u = 0; u < rig.width_px; ++u) {
      const bool near_person = u >= left - 4 && u <= right + 4 && v >= top - 4 && v <= bottom + 4;
      if (!near_person && material_at(u, v) == "concrete") wall.push_back(thermal_display_grey(thermal.at(u, v) - 273.15));
    }
  }
  ASSERT_GT(face.size(), 200u);
  ASSERT_GT(wall.size(), 10000u);
  const double contrast = mean_of(face) - mean_of(wall);
  const double worst_contrast = percentile(face, 0.05) - percentile(wall, 0.95);
  std::printf("skin vs 15 C wall (display span 10-40 C): face grey %.1f (%zu px), wall grey %.1f (%zu px): contrast "
              "%.1f grey levels (5th percentile of face minus 95th of wall: %.1f)\n",
              mean_of(face), face.size(), mean_of(wall), wall.size(), contrast, worst_contrast);
  RecordProperty("skin_wall_contrast_grey", std::to_string(contrast));
  EXPECT_GE(contrast, 100.0);
  EXPECT_GE(worst_contrast, 100.0);
}

TEST(ThermalImage, AcceptanceTemporalNoiseOnAFlatWallIsTheNetd) {
  TempDir dir;
  Rig rig;
  rig.width_px = 160;
  rig.height_px = 128;
  const sim::Scene scene = load_test_scene(dir, camera_scene_yaml(rig, kWallFillingTheView));
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame f = simulator.simulate(0);
  constexpr int kFrames = 30;
  std::vector<TemperatureImage> frames;
  for (int k = 0; k < kFrames; ++k) {
    frames.push_back(sim::render_thermal_image(simulator.world(), simulator.calibration().thermal, f.ego.world_from_body,
                                               kAmbientC, simulator.seed(), static_cast<std::uint64_t>(k)));
  }
  std::vector<double> temporal_std, temporal_mean;
  for_centre_patch(rig, 16, [&](int u, int v) {
    std::vector<double> series;
    for (const auto& image : frames) series.push_back(image.at(u, v));
    temporal_std.push_back(std_of(series));
    temporal_mean.push_back(mean_of(series));
  });
  const double netd = mean_of(temporal_std);
  std::printf("temporal noise on a flat wall: %.4f K (std over %d frames per pixel, mean over %zu pixels; NETD 0.05 K); "
              "spread of the per-pixel means %.4f K\n",
              netd, kFrames, temporal_std.size(), std_of(temporal_mean));
  RecordProperty("temporal_noise_k", std::to_string(netd));
  EXPECT_NEAR(netd, 0.05, 0.01);
  // The per-pixel means keep the fixed pattern (0.05 K) plus what is left of the temporal noise.
  EXPECT_NEAR(std_of(temporal_mean), std::hypot(0.05, 0.05 / std::sqrt(kFrames)), 0.015);
  // The wall is at ambient, so its mean is the ambient (ε·B(T_amb) + (1 − ε)·B(T_amb)).
  EXPECT_NEAR(mean_of(temporal_mean), kAmbientK, 0.01);
}

TEST(ThermalImage, TheFixedPatternIsTheSameEveryFrameAndDiffersBetweenPixels) {
  TempDir dir;
  Rig rig;
  rig.width_px = 160;
  rig.height_px = 128;
  const sim::Scene scene = load_test_scene(dir, camera_scene_yaml(rig, kWallFillingTheView));
  sim::ThermalOptions fixed_only;
  fixed_only.netd_k = 0;
  const TemperatureImage a = thermal_of(scene, fixed_only, 0);
  const TemperatureImage b = thermal_of(scene, fixed_only, 7);
  EXPECT_TRUE(a.kelvin == b.kelvin) << "the fixed pattern changed between frames 0 and 7";
  std::vector<double> patch;
  for_centre_patch(rig, 16, [&](int u, int v) { patch.push_back(a.at(u, v)); });
  std::printf("fixed-pattern offset across a flat wall: %.4f K (0.05 K asked)\n", std_of(patch));
  EXPECT_NEAR(std_of(patch), 0.05, 0.01);

  // With every noise off the wall is flat; with the temporal noise on, frames differ.
  const TemperatureImage flat = thermal_of(scene, sim::ThermalOptions::ideal());
  const auto [lo, hi] = std::minmax_element(flat.kelvin.begin(), flat.kelvin.end());
  EXPECT_LT(*hi - *lo, 1e-4);
  EXPECT_FALSE(thermal_of(scene, {}, 0).kelvin == thermal_of(scene, {}, 1).kelvin);

  // A different seed gives a different pattern.
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame f = simulator.simulate(0);
  const TemperatureImage other = sim::render_thermal_image(simulator.world(), simulator.calibration().thermal,
                                                           f.ego.world_from_body, kAmbientC, simulator.seed() + 1, 0,
                                                           fixed_only);
  EXPECT_FALSE(other.kelvin == a.kelvin);
}

TEST(ThermalImage, TheGainActsOnTheDifferenceFromAmbient) {
  TempDir dir;
  Rig rig;
  rig.width_px = 160;
  rig.height_px = 128;
  const sim::Scene scene = load_test_scene(
      dir, camera_scene_yaml(rig, kWallFillingTheView, "", "  concrete: {emissivity: 1.0, temperature_c: 45}\n"));
  sim::ThermalOptions gain_only = sim::ThermalOptions::ideal();
  gain_only.fixed_gain_fraction = 0.005;
  const TemperatureImage image = thermal_of(scene, gain_only);
  std::vector<double> relative;
  for_centre_patch(rig, 16, [&](int u, int v) { relative.push_back((image.at(u, v) - kAmbientK) / 30.0); });
  std::printf("gain spread on a wall 30 K above ambient: %.4f (0.005 asked)\n", std_of(relative));
  EXPECT_NEAR(mean_of(relative), 1.0, 0.002);
  EXPECT_NEAR(std_of(relative), 0.005, 0.001);
}

TEST(CameraImages, DoNotDependOnTheThreadCountAndReportTheirCost) {
  TempDir dir;
  const Rig rig;
  const std::string world =
      kGround + "  - {mesh: assets/primitives/box.obj, material: concrete, transform: {position_m: [8.1, 0, 0], scale: "
                "[0.2, 20, 6]}}\n";
  const sim::Scene scene = load_test_scene(
      dir, camera_scene_yaml(rig, world,
                             "  - {model: humanoid, height_m: 1.78, position_m: [4, 0.5, 0], heading_deg: 200}\n"
                             "  - {model: humanoid, kind: dummy, position_m: [6, -1.5, 0], heading_deg: 160}\n"));
  auto render = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    sim::SimulatorOptions options;
    options.caster.threads = threads;
    sim::Simulator simulator(scene, options);
    const sim::SimulatedFrame frame = simulator.simulate(0);
    Rendered out;
    const auto start = std::chrono::steady_clock::now();
    out.color = simulator.camera_image(frame);
    const auto middle = std::chrono::steady_clock::now();
    out.thermal = simulator.thermal_image(frame);
    const auto end = std::chrono::steady_clock::now();
    std::printf("%d thread(s): color image %.1f ms, thermal image %.1f ms (640x512)\n", threads,
                std::chrono::duration<double, std::milli>(middle - start).count(),
                std::chrono::duration<double, std::milli>(end - middle).count());
    return out;
  };
  const Rendered one = render(1), two = render(2);
  EXPECT_TRUE(one.color.rgb == two.color.rgb);
  EXPECT_TRUE(one.thermal.kelvin == two.thermal.kelvin);
}

TEST(CameraImages, OnlyTheFrameLastSimulatedCanBeRendered) {
  TempDir dir;
  Rig rig;
  rig.width_px = 64;
  rig.height_px = 48;
  sim::Scene scene = load_test_scene(dir, camera_scene_yaml(rig, kGround));
  scene.frames = 3;
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame early = simulator.simulate(0);
  const sim::SimulatedFrame late = simulator.simulate(2);
  EXPECT_THROW((void)simulator.camera_image(early), std::logic_error);
  EXPECT_THROW((void)simulator.thermal_image(early), std::logic_error);
  EXPECT_EQ(simulator.camera_image(late).width_px, 64);
  EXPECT_EQ(simulator.thermal_image(late).height_px, 48);
}

// ---- the color camera ----

TEST(ColorImage, ARedPlateFillsItsPixelsAndTheSkyIsTheSkyGradient) {
  TempDir dir;
  const Rig rig;
  // A 2 m × 2 m plate, red in its own material file, 6 m ahead, centred at the camera height.
  write_text(dir / "red.mtl", "newmtl metal_red\nKd 0.8 0.05 0.05\n");
  write_text(dir / "plate.obj", "mtllib red.mtl\n" + plate_obj(2.0, 2.0, "metal_red"));
  const std::string world =
      kGround + "  - {mesh: plate.obj, material: concrete, transform: {position_m: [6, 0, 1.5]}}\n";
  const sim::Scene scene = load_test_scene(dir, camera_scene_yaml(rig, world));
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame frame = simulator.simulate(0);
  const Rgb8Image image = simulator.camera_image(frame);
  ASSERT_EQ(image.width_px, 640);
  ASSERT_EQ(image.height_px, 512);
  ASSERT_EQ(image.rgb.size(), 640u * 512u * 3u);

  // The plate's edges, by this file's pinhole: y = ±1 m and z = 1.5 ± 1 m at 6 m.
  const double f = rig.focal_px(), half_px = f * 1.0 / 6.0;
  const int u0 = static_cast<int>(std::ceil(rig.cx_px() - half_px + 1));
  const int u1 = static_cast<int>(std::floor(rig.cx_px() + half_px - 1));
  const int v0 = static_cast<int>(std::ceil(rig.cy_px() - half_px + 1));
  const int v1 = static_cast<int>(std::floor(rig.cy_px() + half_px - 1));
  size_t red = 0, total = 0;
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const auto c = image.at(u, v);
      ++total;
      if (c[0] > 2 * c[1] && c[0] > 2 * c[2] && c[0] > 150) ++red;
    }
  }
  std::printf("red plate: %zu of %zu pixels red-dominant; centre pixel %d %d %d\n", red, total, image.at(320, 256)[0],
              image.at(320, 256)[1], image.at(320, 256)[2]);
  EXPECT_EQ(red, total);
  EXPECT_GT(total, 50000u);
  // Facing the camera, the headlight and ambient add to 1: the base colour itself, sRGB-encoded.
  EXPECT_NEAR(image.at(320, 256)[0], sim::encode_srgb(0.8f), 1);
  EXPECT_NEAR(image.at(320, 256)[1], sim::encode_srgb(0.05f), 1);
  EXPECT_EQ(sim::encode_srgb(0.8f), 231);
  EXPECT_EQ(sim::encode_srgb(1.0f), 255);
  EXPECT_EQ(sim::encode_srgb(0.0f), 0);
  // Just outside the plate: not red.
  EXPECT_LT(image.at(u1 + 4, 256)[0], 2 * image.at(u1 + 4, 256)[2] + 1);

  // Above the plate and the horizon every pixel is the sky colour of its ray.
  const Eigen::Isometry3d world_from_optical = frame.ego.world_from_body * simulator.calibration().camera.body_from_optical();
  size_t sky = 0;
  for (int v = 0; v < v0 - 10; ++v) {
    for (int u = 0; u < rig.width_px; ++u) {
      const sim::Ray ray = sim::pixel_centre_ray(simulator.calibration().camera.intrinsics, world_from_optical, u, v);
      const auto expected = sim::sky_color(ray.direction);
      const auto c = image.at(u, v);
      ASSERT_EQ(c[0], sim::encode_srgb(expected[0])) << u << ", " << v;
      ASSERT_EQ(c[1], sim::encode_srgb(expected[1])) << u << ", " << v;
      ASSERT_EQ(c[2], sim::encode_srgb(expected[2])) << u << ", " << v;
      EXPECT_GT(c[2], c[0]) << "the sky is bluish";
      ++sky;
    }
  }
  EXPECT_GT(sky, 30000u);
  // The gradient: deeper toward the zenith.
  const auto horizon = sim::sky_color(Eigen::Vector3f(1, 0, 0)), zenith = sim::sky_color(Eigen::Vector3f(0, 0, 1));
  EXPECT_GT(horizon[0], zenith[0]);
  EXPECT_GT(image.at(320, 100)[0], image.at(320, 0)[0]);
}

TEST(MaterialColors, PeopleKeepTheirMeshColoursADummyIsOrangeAndPrimitivesTakeTheSceneMaterial) {
  TempDir dir;
  const Rig rig;
  const sim::Scene scene = load_test_scene(
      dir, camera_scene_yaml(rig, kGround,
                             "  - {model: humanoid, height_m: 1.78, position_m: [5, 0, 0], heading_deg: 180}\n"
                             "  - {model: humanoid, kind: dummy, position_m: [5, 3, 0], heading_deg: 180}\n"));
  sim::Simulator simulator(scene);
  (void)simulator.simulate(0);
  const sim::World& world = simulator.world();
  // Rays at chest and head height through each person, and one down onto the ground.
  auto hit_of = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
    std::vector<sim::Ray> ray(1);
    ray[0] = sim::Ray{from.cast<float>(), (to - from).normalized().cast<float>(), 0.0f, 100.0f};
    std::vector<sim::RayHit> hit(1);
    world.caster().intersect(ray, hit);
    EXPECT_TRUE(hit[0].hit());
    return world.surface(hit[0]);
  };
  const Eigen::Vector3d eye(0, 0, 1.5);
  const sim::SurfacePoint chest = hit_of(eye, {5, 0, 1.3});
  const sim::SurfacePoint head = hit_of(eye, {5, 0, 1.65});
  const sim::SurfacePoint dummy = hit_of(eye, {5, 3, 1.3});
  const sim::SurfacePoint ground = hit_of(eye, {3, -2, 0});
  EXPECT_EQ(chest.material->name, "clothing");
  EXPECT_EQ(head.material->name, "skin");
  // humanoid.glb's base colours.
  EXPECT_NEAR(chest.color[0], 0.20f, 1e-6);
  EXPECT_NEAR(chest.color[1], 0.25f, 1e-6);
  EXPECT_NEAR(chest.color[2], 0.40f, 1e-6);
  EXPECT_NEAR(head.color[0], 0.80f, 1e-6);
  EXPECT_NEAR(head.color[1], 0.62f, 1e-6);
  EXPECT_NEAR(head.color[2], 0.52f, 1e-6);
  EXPECT_EQ(dummy.material->name, "dummy");
  EXPECT_TRUE(dummy.color == *sim::table_material_color("dummy"));
  EXPECT_GT(dummy.color[0], 2 * dummy.color[1]) << "a dummy is orange";
  // The primitive plane's own material ("default") is not in the table: the scene's `ground`.
  EXPECT_EQ(ground.material->name, "ground");
  EXPECT_TRUE(ground.color == *sim::table_material_color("ground"));

  // Every default-table material has a colour, and mesh names resolve by token.
  const sim::MaterialTable defaults = sim::MaterialTable::defaults();
  for (const sim::Material& m : defaults.all()) {
    EXPECT_TRUE(sim::table_material_color(m.name).has_value()) << m.name;
  }
  EXPECT_TRUE(sim::fallback_material_color("Skin.001") == *sim::table_material_color("skin"));
  EXPECT_TRUE(sim::fallback_material_color("wall-concrete") == *sim::table_material_color("concrete"));
  EXPECT_TRUE(sim::fallback_material_color("paint_7") == sim::kUnknownMaterialColor);
}

}  // namespace
}  // namespace radar4d::testing

namespace radar4d::testing {
namespace {

// The centre pixel's colour of a 2 m plate 6 m ahead whose mesh material is `name` with the
// file colour `kd`, placed with the scene material `scene_material`.
std::array<std::uint8_t, 3> plate_colour(const std::string& name, const std::string& kd, const std::string& scene_material) {
  TempDir dir;
  write_text(dir / "plate.mtl", "newmtl " + name + "\nKd " + kd + "\n");
  write_text(dir / "plate.obj", "mtllib plate.mtl\n" + plate_obj(2.0, 2.0, name));
  const std::string world = "  - {mesh: plate.obj, material: " + scene_material + ", transform: {position_m: [6, 0, 1.5]}}\n";
  const sim::Scene scene = load_test_scene(dir, camera_scene_yaml(Rig{}, world));
  sim::Simulator simulator(scene);
  const Rgb8Image image = simulator.camera_image(simulator.simulate(0));
  const auto c = image.at(320, 256);
  return {c[0], c[1], c[2]};
}

TEST(ColorImage, AUserMaterialKeepsItsFileColourAndAPlaceholderTakesTheScenesMaterial) {
  // A custom name the material table does not know, with its own yellow: the file's colour.
  const auto paint = plate_colour("yellow_paint", "0.9 0.8 0.05", "metal");
  EXPECT_NEAR(paint[0], sim::encode_srgb(0.9f), 1);
  EXPECT_NEAR(paint[2], sim::encode_srgb(0.05f), 1);
  // The same colour under a placeholder name: the scene's `material: metal` decides the look.
  const auto placeholder = plate_colour("default", "0.9 0.8 0.05", "metal");
  const auto metal = *sim::table_material_color("metal");
  EXPECT_NEAR(placeholder[0], sim::encode_srgb(metal[0]), 1);
  EXPECT_NEAR(placeholder[2], sim::encode_srgb(metal[2]), 1);
}

}  // namespace
}  // namespace radar4d::testing
