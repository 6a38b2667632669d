// Analytic physics of the radar model, end to end through Embree: known geometry gives known
// ranges, angles, powers and Doppler.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <functional>
#include <numeric>
#include <tuple>

#include "core/rotation.hpp"
#include "sim/radar/ray_grid.hpp"
#include "sim/simulator.hpp"
#include "tests/sim/sim_test_scenes.hpp"

namespace radar4d::sim {
namespace {

using testing::TempDir;
using testing::load_test_scene;
using testing::plate_obj;
using testing::scene_yaml;
using testing::write_text;

double to_db(double linear) { return 10.0 * std::log10(linear); }
double from_db(double db) { return std::pow(10.0, db / 10.0); }

// Sum over frames of the linear power of the points that satisfy `keep`, divided by frames.
template <typename Keep>
double mean_linear_power(Simulator& simulator, int frames, Keep keep) {
  double total = 0.0;
  for (int f = 0; f < frames; ++f) {
    for (const RadarPoint& p : simulator.simulate(f).radar.points) {
      if (keep(p)) total += from_db(p.power_db);
    }
  }
  return total / frames;
}

TEST(AnalyticPhysics, PlateAtTenMetresLandsAtItsRangeAndAngles) {
  TempDir dir;
  write_text(dir / "plate.obj", plate_obj(1.0, 1.0, "concrete"));
  const Scene scene = load_test_scene(
      dir, scene_yaml("  - {mesh: plate.obj, transform: {position_m: [10, 0, 0]}}\n", "", "false_alarms: false"));
  Simulator simulator(scene);
  const double half_angle = std::atan(0.5 / 10.0);
  size_t points = 0;
  for (int f = 0; f < 10; ++f) {
    const auto frame = simulator.simulate(f);
    ASSERT_FALSE(frame.radar.points.empty()) << "frame " << f;
    for (const RadarPoint& p : frame.radar.points) {
      EXPECT_NEAR(p.range_m, 10.0, 0.1);
      EXPECT_LE(std::abs(p.azimuth_rad), half_angle + deg_to_rad(0.5));
      EXPECT_LE(std::abs(p.elevation_rad), half_angle + deg_to_rad(0.8));
      EXPECT_NEAR(std::hypot(p.x_m, p.y_m, p.z_m), p.range_m, 1e-4);
      EXPECT_NEAR(p.x_m, 10.0, 0.1);
      EXPECT_EQ(p.label, 0);
      ++points;
    }
  }
  EXPECT_GT(points, 20u);
}

TEST(AnalyticPhysics, PlateRcsMatchesItsBackscatter) {
  TempDir dir;
  write_text(dir / "plate.obj", plate_obj(1.0, 1.0, "concrete"));
  const Scene scene = load_test_scene(dir, scene_yaml("  - {mesh: plate.obj, transform: {position_m: [10.05, 0, 0]}}\n"));
  Simulator simulator(scene);
  // σ = 4·ρ·A·[(1 − k_s)·cos θ + k_s·|cos 2θ|ⁿ] at normal incidence = 4 · 0.11 · 1 m².
  const double expected_dbsm = to_db(4 * 0.11);
  for (int f = 0; f < 5; ++f) {
    double rcs = 0.0;
    for (const RadarPoint& p : simulator.simulate(f).radar.points) rcs += from_db(p.rcs_dbsm);
    EXPECT_NEAR(to_db(rcs), expected_dbsm, 0.5) << "frame " << f;
  }
}

// A 10 cm metal plate is smaller than a resolution cell: its power falls as R⁻⁴.
TEST(AnalyticPhysics, SmallTargetLosesTwelveDecibelsFromTenToTwentyMetres) {
  TempDir dir;
  write_text(dir / "small.obj", plate_obj(0.1, 0.1, "metal"));
  auto power_at = [&](double range_m) {
    const Scene scene = load_test_scene(
        dir, scene_yaml("", "  - {model: small.obj, position_m: [" + std::to_string(range_m) + ", 0, 0], heading_deg: 0}\n"));
    Simulator simulator(scene);
    return mean_linear_power(simulator, 20, [](const RadarPoint& p) { return p.instance == 1; });
  };
  const double near = power_at(10.05);
  const double far = power_at(20.05);
  ASSERT_GT(near, 0.0);
  ASSERT_GT(far, 0.0);
  EXPECT_NEAR(to_db(near) - to_db(far), 12.0, 1.5);
  // And the absolute level: σ = 4 · 1.0 · 0.01 m² at 10.05 m gives SNR_ref + 10·log10(0.04) − 40·log10(1.005).
  EXPECT_NEAR(to_db(near), 45.0 + to_db(0.04) - 40 * std::log10(1.005), 1.0);
}

// A wall filling the beam: each cell's patch grows as R², so the power falls as R⁻².
TEST(AnalyticPhysics, WallFillingTheBeamLosesSixDecibelsFromTenToTwentyMetres) {
  TempDir dir;
  write_text(dir / "wall.obj", plate_obj(200.0, 80.0, "concrete"));
  auto power_at = [&](double range_m) {
    const Scene scene = load_test_scene(
        dir, scene_yaml("  - {mesh: wall.obj, transform: {position_m: [" + std::to_string(range_m) + ", 0, 0]}}\n"));
    Simulator simulator(scene);
    size_t count = 0;
    double total = 0.0;
    for (int f = 0; f < 5; ++f) {
      for (const RadarPoint& p : simulator.simulate(f).radar.points) {
        if (std::abs(p.azimuth_rad) < deg_to_rad(5) && std::abs(p.elevation_rad) < deg_to_rad(3)) {
          total += from_db(p.power_db);
          ++count;
        }
      }
    }
    EXPECT_GT(count, 20u);
    return total / static_cast<double>(count);
  };
  EXPECT_NEAR(to_db(power_at(10.05)) - to_db(power_at(20.05)), 6.0, 1.5);
}

std::string moving_plate(double from_m, double to_m, double duration_s) {
  return "  - model: plate.obj\n    heading_deg: 0\n    path:\n      - {t_s: 0, position_m: [" + std::to_string(from_m) +
         ", 0, 0]}\n      - {t_s: " + std::to_string(duration_s) + ", position_m: [" + std::to_string(to_m) + ", 0, 0]}\n";
}

TEST(AnalyticPhysics, ApproachingTargetHasNegativeDoppler) {
  TempDir dir;
  write_text(dir / "plate.obj", plate_obj(0.5, 0.5, "metal"));
  for (const auto& [from, to, expected] : {std::tuple{20.0, 10.0, -2.0}, std::tuple{10.0, 20.0, 2.0}}) {
    const Scene scene = load_test_scene(dir, scene_yaml("", moving_plate(from, to, 5.0)));
    Simulator simulator(scene);
    size_t points = 0;
    for (int f = 0; f < 10; ++f) {
      for (const RadarPoint& p : simulator.simulate(f).radar.points) {
        ASSERT_EQ(p.instance, 1);
        EXPECT_NEAR(p.doppler_mps, expected, 0.1);
        ++points;
      }
    }
    EXPECT_GT(points, 10u);
  }
}

TEST(AnalyticPhysics, DopplerBeyondTheUnambiguousIntervalWraps) {
  TempDir dir;
  write_text(dir / "plate.obj", plate_obj(0.5, 0.5, "metal"));
  // Approaching at 25 m/s folds into +15 m/s with the ±20 m/s preset.
  const Scene scene = load_test_scene(dir, scene_yaml("", moving_plate(30.0, 5.0, 1.0)));
  Simulator simulator(scene);
  size_t points = 0;
  for (int f = 0; f < 5; ++f) {
    for (const RadarPoint& p : simulator.simulate(f).radar.points) {
      EXPECT_NEAR(p.doppler_mps, 15.0, 0.1);
      ++points;
    }
  }
  EXPECT_GT(points, 0u);
}

// A closed room around the radar so that static points fill the field of view.
std::string room() {
  return "  - {mesh: wall.obj, transform: {position_m: [30, 0, 0]}}\n"                          // ahead
         "  - {mesh: wall.obj, transform: {position_m: [10, 9, 0], rpy_deg: [0, 0, 90]}}\n"      // left
         "  - {mesh: wall.obj, transform: {position_m: [10, -9, 0], rpy_deg: [0, 0, -90]}}\n"    // right
         "  - {mesh: wall.obj, transform: {position_m: [10, 0, -1.5], rpy_deg: [0, 90, 0]}}\n";  // floor
}

TEST(AnalyticPhysics, EgoForwardMotionGivesStaticPointsMinusVCosAngle) {
  TempDir dir;
  write_text(dir / "wall.obj", plate_obj(80.0, 80.0, "concrete"));
  const std::string ego = "  trajectory:\n    - {t_s: 0, position_m: [0, 0, 0]}\n    - {t_s: 10, position_m: [30, 0, 0]}\n";
  const Scene scene = load_test_scene(dir, scene_yaml(room(), "", "false_alarms: false", ego));
  Simulator simulator(scene);
  size_t points = 0, off_axis = 0;
  for (int f = 0; f < 5; ++f) {
    for (const RadarPoint& p : simulator.simulate(f).radar.points) {
      // The radar looks along the velocity, so the angle off it is the angle off +x.
      const double cos_angle = p.x_m / p.range_m;
      EXPECT_NEAR(p.doppler_mps, -3.0 * cos_angle, 0.1) << "az " << p.azimuth_rad << " el " << p.elevation_rad;
      if (cos_angle < 0.9) ++off_axis;
      ++points;
    }
  }
  EXPECT_GT(points, 500u);
  EXPECT_GT(off_axis, 50u);  // the test covers directions where cos differs from 1
}

TEST(AnalyticPhysics, YawingEgoAddsTheLeverArmVelocity) {
  TempDir dir;
  write_text(dir / "wall.obj", plate_obj(80.0, 80.0, "concrete"));
  // Turning on the spot at 0.5 rad/s with the radar 2 m ahead of the body origin.
  const double omega = 0.5;
  const std::string ego = "  trajectory:\n    - {t_s: 0, rpy_deg: [0, 0, 0]}\n    - {t_s: 2, rpy_deg: [0, 0, " +
                          std::to_string(rad_to_deg(2 * omega)) + "]}\n";
  std::string yaml = scene_yaml(room(), "", "false_alarms: false", ego, 10);
  const std::string mount = "mount: {position_m: [0, 0, 0]}";
  yaml.replace(yaml.find(mount), mount.size(), "mount: {position_m: [2, 0, 0.5]}");
  const Scene scene = load_test_scene(dir, yaml);
  Simulator simulator(scene);
  const int frame = 4;
  const double yaw = omega * frame / 10.0;
  const Eigen::Matrix3d world_from_body = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d sensor_velocity = Eigen::Vector3d(0, 0, omega).cross(world_from_body * Eigen::Vector3d(2, 0, 0.5));
  size_t points = 0, strong = 0;
  for (const RadarPoint& p : simulator.simulate(frame).radar.points) {
    const Eigen::Vector3d direction = world_from_body * Eigen::Vector3d(p.x_m, p.y_m, p.z_m).normalized();
    const double expected = -sensor_velocity.dot(direction);
    EXPECT_NEAR(p.doppler_mps, expected, 0.1);
    if (std::abs(expected) > 0.5) ++strong;
    ++points;
  }
  EXPECT_GT(points, 200u);
  EXPECT_GT(strong, 50u);  // the lever-arm term is large enough to be seen
}

// Geometry just inside and beyond the maximum range and beyond the field of view, with
// measurement noise and false alarms on.
std::string edges_world() {
  return "  - {mesh: wall.obj, transform: {position_m: [41.95, 0, 0], scale: [1, 0.1, 0.05]}}\n"
         "  - {mesh: wall.obj, transform: {position_m: [45, 0, 0]}}\n"
         "  - {mesh: wall.obj, transform: {position_m: [0, 5, 0], rpy_deg: [0, 0, 90]}}\n"
         "  - {mesh: wall.obj, transform: {position_m: [0, 0, -2], rpy_deg: [0, 90, 0]}}\n";
}

TEST(AnalyticPhysics, NoPointBeyondMaxRangeOrOutsideTheFieldOfView) {
  TempDir dir;
  write_text(dir / "wall.obj", plate_obj(200.0, 200.0, "metal"));
  const Scene scene = load_test_scene(dir, scene_yaml(edges_world(), "", ""));
  Simulator simulator(scene);
  const double half_az = deg_to_rad(50.0), half_el = deg_to_rad(15.0);
  float farthest = 0.0f;
  size_t points = 0, false_alarms = 0;
  for (int f = 0; f < 20; ++f) {
    const auto frame = simulator.simulate(f);
    false_alarms += frame.detection.false_alarms;
    for (const RadarPoint& p : frame.radar.points) {
      EXPECT_LE(p.range_m, 42.0f);
      EXPECT_GE(p.range_m, 0.5f);
      EXPECT_LE(std::abs(p.azimuth_rad), half_az + 1e-6);
      EXPECT_LE(std::abs(p.elevation_rad), half_el + 1e-6);
      farthest = std::max(farthest, p.range_m);
      ++points;
    }
  }
  EXPECT_GT(points, 1000u);
  EXPECT_GT(farthest, 41.5f);  // the strip just inside the range is seen
  EXPECT_GT(false_alarms, 0u);  // they were on, and they obey the limits too
}

TEST(AnalyticPhysics, NeverMoreThanMaxPointsAndTheStrongestAreKept) {
  TempDir dir;
  write_text(dir / "wall.obj", plate_obj(200.0, 200.0, "metal"));
  const Scene uncapped_scene = load_test_scene(dir, scene_yaml(edges_world(), "", ""));
  Simulator uncapped(uncapped_scene);
  const auto all = uncapped.simulate(3).radar.points;
  const Scene capped_scene = load_test_scene(dir, scene_yaml(edges_world(), "", "max_points: 40"));
  Simulator capped(capped_scene);
  const auto frame = capped.simulate(3);
  ASSERT_GT(all.size(), 40u);
  ASSERT_EQ(frame.radar.points.size(), 40u);
  EXPECT_EQ(frame.detection.dropped, all.size() - 40);
  std::vector<float> strongest;
  for (const auto& p : all) strongest.push_back(p.power_db);
  std::sort(strongest.begin(), strongest.end(), std::greater<>());
  strongest.resize(40);
  std::vector<float> kept;
  for (const auto& p : frame.radar.points) kept.push_back(p.power_db);
  std::sort(kept.begin(), kept.end(), std::greater<>());
  EXPECT_EQ(kept, strongest);
}

}  // namespace
}  // namespace radar4d::sim

namespace radar4d::sim {
namespace {

// radar-model.md: person materials are scaled so that a standing adult seen from the front
// sums to about −5 dBsm at 77 GHz. Σσ over the rays that hit the person, several jitters.
TEST(AnalyticPhysics, StandingAdultFromTheFrontSumsToAboutMinusFiveDbsm) {
  TempDir dir;
  const Scene scene = load_test_scene(
      dir, scene_yaml("", "  - {model: humanoid, height_m: 1.78, position_m: [10, 0, 0], heading_deg: 180}\n"));
  World world(scene, {});
  const RadarParams& params = scene.sensors.radar.params;
  std::vector<Eigen::Vector3d> corners;
  for (int c = 0; c < 8; ++c) {
    const WorldBox& b = world.person_box(0);
    corners.emplace_back((c & 1) ? b.max_m.x() : b.min_m.x(), (c & 2) ? b.max_m.y() : b.min_m.y(),
                         (c & 4) ? b.max_m.z() : b.min_m.z());
  }
  const std::vector<AngularBox> boxes = {*angular_box_of(corners, params)};
  double sigma_sum = 0;
  const int frames = 8;
  for (int f = 0; f < frames; ++f) {
    const auto radar_rays = generate_radar_rays(params, CounterRng(1, static_cast<std::uint64_t>(f), RandomStream::kRayJitter), boxes);
    std::vector<Ray> rays;
    for (const auto& r : radar_rays) rays.push_back(Ray{Eigen::Vector3f::Zero(), r.direction, 1e-3f, 42.0f});
    std::vector<RayHit> hits(rays.size());
    world.caster().intersect(rays, hits);
    for (size_t i = 0; i < rays.size(); ++i) {
      if (!hits[i].hit()) continue;
      const SurfacePoint s = world.surface(hits[i]);
      ASSERT_EQ(s.instance, 1);
      sigma_sum += RadarModel::backscatter_m2(*s.material, hits[i].t_m, radar_rays[i].solid_angle_sr,
                                              std::abs(hits[i].normal.dot(rays[i].direction)));
    }
  }
  EXPECT_NEAR(to_db(sigma_sum / frames), -5.0, 1.0);
}

}  // namespace
}  // namespace radar4d::sim
