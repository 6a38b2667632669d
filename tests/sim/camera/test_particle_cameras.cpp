// Particles in the color camera and the thermal proxy (sim/camera/camera_images.hpp,
// radar-model.md "Particles"): a plate and the sky seen through a box of known thickness show
// exactly T = exp(−β·ρ·d) of their own value and (1 − T) of the medium's; two boxes composite
// front to back; and the acceptance figures of the "Field conditions" issue: behind car-wash
// spray a person's contrast falls below 10 % of the clear scene in both the camera and the
// thermal image (the paper's Fig. 1), behind smoke below 10 % in the camera but at least 70 % in
// the thermal image; the labels never change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/label_image.hpp"
#include "core/thermal_display.hpp"
#include "sim/camera/camera_images.hpp"
#include "sim/camera/label_camera.hpp"
#include "sim/camera/lwir_band.hpp"
#include "sim/particles/particle_media.hpp"
#include "sim/simulator.hpp"
#include "tests/sim/sim_test_scenes.hpp"

namespace radar4d::testing {
namespace {

constexpr double kAmbientC = 15.0;
constexpr double kAmbientK = kAmbientC + 273.15;

// Both cameras at 1.5 m on the rig at the origin, level, looking along +x, same intrinsics (so
// the thermal labels index the color image too).
struct Rig {
  int width_px = 640;
  int height_px = 512;
  double hfov_deg = 45;
};

std::string camera_scene_yaml(const Rig& rig, const std::string& world, const std::string& people,
                              const std::string& particles, const std::string& materials = "") {
  std::ostringstream s;
  s << "version: 1\nname: particles\nseed: 11\nframes: 1\nframe_rate_hz: 10\nambient_c: " << kAmbientC << "\n";
  if (!materials.empty()) s << "materials:\n" << materials;
  s << "world:\n" << world;
  const std::string camera = "{width_px: " + std::to_string(rig.width_px) +
                             ", height_px: " + std::to_string(rig.height_px) +
                             ", hfov_deg: " + std::to_string(rig.hfov_deg) + ", mount: {position_m: [0, 0, 1.5]}}";
  s << "sensors:\n  radar: {preset: hugin-a3, mount: {position_m: [0, 0, 0]}, " << kQuietRadar << "}\n"
    << "  thermal: " << camera << "\n  camera: " << camera << "\n";
  if (!people.empty()) s << "people:\n" << people;
  if (!particles.empty()) s << "particles:\n" << particles;
  return s.str();
}

const std::string kGround =
    "  - {mesh: assets/primitives/plane.obj, material: ground, transform: {position_m: [10, 0, 0], scale: [60, 60, "
    "1]}}\n";

// ---- analytic ----

TEST(ParticleCameras, APlateAndTheSkyBehindAKnownSlabShowExactlyTheTransmittance) {
  TempDir dir;
  Rig rig;
  rig.width_px = 160;
  rig.height_px = 128;
  // A blackbody wall at 35 °C, its face at x = 5 m, filling the image below the horizon (its top
  // edge at the camera height); sky above. A spray slab x ∈ [1, 3] m at density 0.5, tall and
  // wide enough that every ray above and below the horizon crosses both x faces.
  const std::string wall =
      "  - {mesh: assets/primitives/box.obj, material: concrete, transform: {position_m: [5.1, 0, -10], scale: [0.2, "
      "40, 11.5]}}\n";
  const std::string slab = "  - {type: spray, box_m: {min: [1, -50, -50], max: [3, 50, 100]}, density: 0.5}\n";
  const std::string materials = "  concrete: {emissivity: 1.0, temperature_c: 35}\n";
  const sim::Scene scene = load_test_scene(dir, camera_scene_yaml(rig, wall, "", slab, materials));
  ASSERT_EQ(scene.particles.size(), 1u);
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame frame = simulator.simulate(0);
  const Rgb8Image color = simulator.camera_image(frame);
  const TemperatureImage thermal =
      sim::render_thermal_image(simulator.world(), simulator.calibration().thermal, frame.ego.world_from_body,
                                kAmbientC, simulator.seed(), 0, sim::ThermalOptions::ideal(), scene.particles);
  const sim::ParticleMedium spray = sim::particle_medium(sim::ParticleType::kSpray);
  const double medium_radiance = sim::lwir_band_radiance(kAmbientK + spray.temperature_offset_k);
  const double wall_radiance = sim::lwir_band_radiance(35.0 + 273.15);
  const double sky_radiance = sim::lwir_band_radiance(kAmbientK - 20.0);

  const Eigen::Isometry3d world_from_optical =
      frame.ego.world_from_body * simulator.calibration().camera.body_from_optical();
  double worst_thermal = 0.0, worst_fraction = 0.0;
  int worst_color = 0;
  size_t wall_pixels = 0, sky_pixels = 0;
  for (int v = 0; v < rig.height_px; v += 3) {
    if (std::abs(v - 63.5) < 3) continue;  // the horizon row: wall edge
    for (int u = 0; u < rig.width_px; u += 3) {
      const sim::Ray ray = sim::pixel_centre_ray(simulator.calibration().camera.intrinsics, world_from_optical, u, v);
      // This file's own path length: the slab's two x faces, 2 m apart.
      const double d = 2.0 / static_cast<double>(ray.direction.x());
      const double t_vis = std::exp(-spray.visible_extinction_per_m * 0.5 * d);
      const double t_lwir = std::exp(-spray.thermal_extinction_per_m * 0.5 * d);
      const bool on_wall = v > 63.5;
      (on_wall ? wall_pixels : sky_pixels)++;
      // Color: the wall's concrete faces the camera, ambient + headlight = 1 times its colour ×
      // |n·d|; the sky its gradient colour.
      std::array<float, 3> behind;
      if (on_wall) {
        const sim::SurfacePoint surface = [&] {
          std::vector<sim::Ray> rays{ray};
          std::vector<sim::RayHit> hits(1);
          simulator.world().caster().intersect(rays, hits);
          EXPECT_TRUE(hits[0].hit());
          const double facing = std::abs(static_cast<double>(hits[0].normal.dot(ray.direction)));
          sim::SurfacePoint p = simulator.world().surface(hits[0]);
          for (auto& c : p.color) c *= static_cast<float>(0.25 + 0.75 * facing);
          return p;
        }();
        behind = surface.color;
      } else {
        behind = sim::sky_color(ray.direction);
      }
      for (int c = 0; c < 3; ++c) {
        const double expected = t_vis * behind[c] + (1.0 - t_vis) * spray.color[c];
        worst_color =
            std::max(worst_color, std::abs(color.at(u, v)[c] - sim::encode_srgb(static_cast<float>(expected))));
      }
      // Thermal: the radiance mix, T of the way from the medium to what lies behind.
      const double l_behind = on_wall ? wall_radiance : sky_radiance;
      const double expected_k = sim::lwir_brightness_temperature(t_lwir * l_behind + (1.0 - t_lwir) * medium_radiance);
      worst_thermal = std::max(worst_thermal, std::abs(thermal.at(u, v) - expected_k));
      const double fraction =
          (sim::lwir_band_radiance(thermal.at(u, v)) - medium_radiance) / (l_behind - medium_radiance);
      worst_fraction = std::max(worst_fraction, std::abs(fraction - t_lwir));
    }
  }
  const double d_axis = 2.0;
  std::printf(
      "slab of spray, rho 0.5, 2 m on axis: T_visible %.4f, T_lwir %.4f; over %zu wall and %zu sky pixels the "
      "color is within %d level(s), the thermal within %.2e K, the transmitted fraction within %.2e\n",
      std::exp(-spray.visible_extinction_per_m * 0.5 * d_axis),
      std::exp(-spray.thermal_extinction_per_m * 0.5 * d_axis), wall_pixels, sky_pixels, worst_color, worst_thermal,
      worst_fraction);
  EXPECT_GT(wall_pixels, 500u);
  EXPECT_GT(sky_pixels, 500u);
  EXPECT_LE(worst_color, 1);  // 8-bit rounding of a float mix
  EXPECT_LT(worst_thermal, 2e-4);
  EXPECT_LT(worst_fraction, 2e-4);

  // Without the particles the same call shows the bare wall: the branch is inert.
  const TemperatureImage bare =
      sim::render_thermal_image(simulator.world(), simulator.calibration().thermal, frame.ego.world_from_body,
                                kAmbientC, simulator.seed(), 0, sim::ThermalOptions::ideal());
  EXPECT_NEAR(bare.at(80, 120), 35.0 + 273.15, 1e-4);
}

TEST(ParticleCameras, TwoVolumesCompositeFrontToBackAndAZeroDensityVolumeIsInvisible) {
  TempDir dir;
  Rig rig;
  rig.width_px = 64;
  rig.height_px = 48;
  const std::string wall =
      "  - {mesh: assets/primitives/box.obj, material: concrete, transform: {position_m: [8.1, 0, -10], scale: [0.2, "
      "40, 30]}}\n";
  const std::string materials = "  concrete: {emissivity: 1.0, temperature_c: 30}\n";
  // Smoke nearer (x 1–2 m), spray farther (x 4–5 m), listed far one first; and an empty dust box.
  const std::string volumes =
      "  - {type: spray, box_m: {min: [4, -50, -50], max: [5, 50, 50]}, density: 0.8}\n"
      "  - {type: smoke, box_m: {min: [1, -50, -50], max: [2, 50, 50]}, density: 2.0}\n"
      "  - {type: dust, box_m: {min: [0.5, -50, -50], max: [7, 50, 50]}, density: 0.0}\n";
  const sim::Scene scene = load_test_scene(dir, camera_scene_yaml(rig, wall, "", volumes, materials));
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame frame = simulator.simulate(0);
  const Rgb8Image color = simulator.camera_image(frame);
  const TemperatureImage thermal =
      sim::render_thermal_image(simulator.world(), simulator.calibration().thermal, frame.ego.world_from_body,
                                kAmbientC, simulator.seed(), 0, sim::ThermalOptions::ideal(), scene.particles);
  const sim::ParticleMedium spray = sim::particle_medium(sim::ParticleType::kSpray);
  const sim::ParticleMedium smoke = sim::particle_medium(sim::ParticleType::kSmoke);
  const Eigen::Isometry3d world_from_optical =
      frame.ego.world_from_body * simulator.calibration().camera.body_from_optical();
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{32, 24}, {5, 40}, {60, 3}}) {
    const sim::Ray ray = sim::pixel_centre_ray(simulator.calibration().camera.intrinsics, world_from_optical, u, v);
    const double d = 1.0 / static_cast<double>(ray.direction.x());  // both slabs 1 m thick
    // Thermal: wall, then spray over it, then smoke over that.
    const double t_spray = std::exp(-spray.thermal_extinction_per_m * 0.8 * d);
    const double t_smoke = std::exp(-smoke.thermal_extinction_per_m * 2.0 * d);
    double l = sim::lwir_band_radiance(30.0 + 273.15);
    l = t_spray * l + (1 - t_spray) * sim::lwir_band_radiance(kAmbientK + spray.temperature_offset_k);
    l = t_smoke * l + (1 - t_smoke) * sim::lwir_band_radiance(kAmbientK + smoke.temperature_offset_k);
    EXPECT_NEAR(thermal.at(u, v), sim::lwir_brightness_temperature(l), 2e-4) << u << ", " << v;
    // Color: the same order; the wall's shading from its own hit.
    std::vector<sim::Ray> rays{ray};
    std::vector<sim::RayHit> hits(1);
    simulator.world().caster().intersect(rays, hits);
    ASSERT_TRUE(hits[0].hit());
    const double facing = std::abs(static_cast<double>(hits[0].normal.dot(ray.direction)));
    const std::array<float, 3> base = simulator.world().surface(hits[0]).color;
    const double tv_spray = std::exp(-spray.visible_extinction_per_m * 0.8 * d);
    const double tv_smoke = std::exp(-smoke.visible_extinction_per_m * 2.0 * d);
    for (int c = 0; c < 3; ++c) {
      double x = base[c] * (0.25 + 0.75 * facing);
      x = tv_spray * x + (1 - tv_spray) * spray.color[c];
      x = tv_smoke * x + (1 - tv_smoke) * smoke.color[c];
      EXPECT_NEAR(color.at(u, v)[c], sim::encode_srgb(static_cast<float>(x)), 1) << u << ", " << v << " channel " << c;
    }
  }
}

// ---- acceptance: a person behind particles, contrast in the display images ----

struct Contrast {
  double camera = 0.0;   // luminance of camera.png's 8-bit levels, person minus background ring
  double thermal = 0.0;  // thermal_display_grey over the default 10–40 °C span, the same
  LabelImage labels;
};

// A person (humanoid, 1.78 m) standing at 8 m in front of a light wall (fabric, the pale linings of
// a car-wash bay or a tent: the dark clothes stand out of it) at 12 m, seen through
// `particles` (none: the clear reference). The person's pixels: its label, 2 px inside the
// mask (clear of the blurred silhouette); the background: label-free pixels in a ring between 4
// and 24 px outside the person's bounding box.
Contrast person_contrast(const std::string& particles) {
  TempDir dir;
  const Rig rig;
  const std::string world =
      kGround +
      "  - {mesh: assets/primitives/box.obj, material: fabric, transform: {position_m: [12.1, 0, 0], "
      "scale: [0.2, 30, 8]}}\n";
  const sim::Scene scene = load_test_scene(
      dir,
      camera_scene_yaml(rig, world, "  - {model: humanoid, height_m: 1.78, position_m: [8, 0, 0], heading_deg: 180}\n",
                        particles));
  sim::Simulator simulator(scene);
  const sim::SimulatedFrame frame = simulator.simulate(0);
  const Rgb8Image color = simulator.camera_image(frame);
  const TemperatureImage thermal = simulator.thermal_image(frame);  // default blur and noise
  Contrast out;
  out.labels = simulator.thermal_labels(frame);
  const LabelImage& labels = out.labels;
  int top = rig.height_px, bottom = -1, left = rig.width_px, right = -1;
  for (int v = 0; v < rig.height_px; ++v) {
    for (int u = 0; u < rig.width_px; ++u) {
      if (labels.at(u, v) != 1) continue;
      top = std::min(top, v), bottom = std::max(bottom, v), left = std::min(left, u), right = std::max(right, u);
    }
  }
  EXPECT_GT(bottom - top, 100) << "the person should stand tall in the image";
  const auto inside_mask = [&](int u, int v) {
    for (int dv = -2; dv <= 2; ++dv) {
      for (int du = -2; du <= 2; ++du) {
        if (!labels.contains(u + du, v + dv) || labels.at(u + du, v + dv) != 1) return false;
      }
    }
    return true;
  };
  const auto luminance = [&](int u, int v) {
    const auto c = color.at(u, v);
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
  };
  const auto grey = [&](int u, int v) {
    return static_cast<double>(thermal_display_grey(thermal.at(u, v) - kZeroCelsiusK));
  };
  double person_cam = 0, person_th = 0, ring_cam = 0, ring_th = 0;
  size_t person_n = 0, ring_n = 0;
  for (int v = std::max(0, top - 24); v <= std::min(rig.height_px - 1, bottom + 24); ++v) {
    for (int u = std::max(0, left - 24); u <= std::min(rig.width_px - 1, right + 24); ++u) {
      if (inside_mask(u, v)) {
        person_cam += luminance(u, v), person_th += grey(u, v), ++person_n;
        continue;
      }
      const bool near_box = u >= left - 4 && u <= right + 4 && v >= top - 4 && v <= bottom + 4;
      if (!near_box && labels.at(u, v) == 0) ring_cam += luminance(u, v), ring_th += grey(u, v), ++ring_n;
    }
  }
  EXPECT_GT(person_n, 1000u);
  EXPECT_GT(ring_n, 5000u);
  out.camera = person_cam / static_cast<double>(person_n) - ring_cam / static_cast<double>(ring_n);
  out.thermal = person_th / static_cast<double>(person_n) - ring_th / static_cast<double>(ring_n);
  return out;
}

TEST(ParticleCameras, AcceptanceCarWashSprayHidesThePersonFromBothCameras) {
  const Contrast clear = person_contrast("");
  const Contrast spray =
      person_contrast("  - {type: spray, box_m: {min: [2, -20, 0], max: [7, 20, 4]}, density: 1.0}\n");
  const double camera_ratio = std::abs(spray.camera) / std::abs(clear.camera);
  const double thermal_ratio = std::abs(spray.thermal) / std::abs(clear.thermal);
  std::printf(
      "car-wash spray (x 2-7 m, density 1) before a person at 8 m: camera contrast %.2f -> %.2f luminance levels "
      "(%.1f %%), thermal contrast %.2f -> %.2f grey levels (%.1f %%)\n",
      clear.camera, spray.camera, 100 * camera_ratio, clear.thermal, spray.thermal, 100 * thermal_ratio);
  RecordProperty("spray_camera_contrast_ratio", std::to_string(camera_ratio));
  RecordProperty("spray_thermal_contrast_ratio", std::to_string(thermal_ratio));
  EXPECT_GT(std::abs(clear.camera), 10.0) << "the clear reference should show the person";
  EXPECT_GT(std::abs(clear.thermal), 50.0) << "the clear reference should show the person";
  EXPECT_LT(camera_ratio, 0.10);
  EXPECT_LT(thermal_ratio, 0.10);
  EXPECT_TRUE(spray.labels.ids == clear.labels.ids) << "particles must not change the labels";
}

TEST(ParticleCameras, AcceptanceSmokeBlindsTheCameraButNotTheThermalCamera) {
  const Contrast clear = person_contrast("");
  // 5 m of smoke: at β = 0.6 /m the camera keeps exp(−3) = 5 % (3 m would keep 17 %, more than the 10 % asked).
  const Contrast smoke =
      person_contrast("  - {type: smoke, box_m: {min: [2, -20, 0], max: [7, 20, 4]}, density: 1.0}\n");
  const double camera_ratio = std::abs(smoke.camera) / std::abs(clear.camera);
  const double thermal_ratio = std::abs(smoke.thermal) / std::abs(clear.thermal);
  std::printf(
      "smoke (x 2-7 m, density 1) before a person at 8 m: camera contrast %.2f -> %.2f luminance levels "
      "(%.1f %%), thermal contrast %.2f -> %.2f grey levels (%.1f %%)\n",
      clear.camera, smoke.camera, 100 * camera_ratio, clear.thermal, smoke.thermal, 100 * thermal_ratio);
  RecordProperty("smoke_camera_contrast_ratio", std::to_string(camera_ratio));
  RecordProperty("smoke_thermal_contrast_ratio", std::to_string(thermal_ratio));
  EXPECT_LT(camera_ratio, 0.10);
  EXPECT_GE(thermal_ratio, 0.70);
  EXPECT_TRUE(smoke.labels.ids == clear.labels.ids) << "particles must not change the labels";
}

}  // namespace
}  // namespace radar4d::testing
