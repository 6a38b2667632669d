// Particles as the radar sees them (radar-model.md, step 6 and "Particles"): two-way
// attenuation through a volume, the volume-clutter detection probability exp(−T/(1+C)), and
// the field behaviour of spray and dust in front of a person (the car-wash acceptance).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <vector>

#include "core/rotation.hpp"
#include "sim/radar/particle_radar.hpp"
#include "sim/simulator.hpp"
#include "tests/sim/sim_test_scenes.hpp"

namespace radar4d::sim {
namespace {

using testing::TempDir;
using testing::load_test_scene;
using testing::plate_obj;
using testing::scene_yaml;
using testing::write_text;

constexpr std::uint16_t kClutter = static_cast<std::uint16_t>(PointLabel::kClutter);
constexpr std::uint16_t kPersonLabel = static_cast<std::uint16_t>(PointLabel::kPerson);
// Everything analytic: no speckle, no thermal false alarms, no measurement noise.
const char* kSilentRadar = "speckle: false, false_alarms: false, measurement_noise: false";

std::string particles_yaml(const std::string& type, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double density,
                           const std::string& velocity = "") {
  std::ostringstream s;
  s << "particles:\n  - {type: " << type << ", box_m: {min: [" << lo.x() << ", " << lo.y() << ", " << lo.z()
    << "], max: [" << hi.x() << ", " << hi.y() << ", " << hi.z() << "]}, density: " << density;
  if (!velocity.empty()) s << ", velocity_mps: " << velocity;
  s << "}\n";
  return s.str();
}

size_t count_label(const std::vector<RadarPoint>& points, std::uint16_t label) {
  return static_cast<size_t>(std::count_if(points.begin(), points.end(), [&](const RadarPoint& p) { return p.label == label; }));
}

TEST(ParticlesRadar, AttenuationTakesTwoAlphaDensityLengthOffAPlateBehindALongBox) {
  TempDir dir;
  write_text(dir / "plate.obj", plate_obj(1.0, 1.0, "concrete"));
  const std::string world = "  - {mesh: plate.obj, transform: {position_m: [20, 0, 0]}}\n";
  const std::string radar = std::string(kSilentRadar) + ", max_points: 200000";
  const Scene clear = load_test_scene(dir, scene_yaml(world, "", radar));
  // Rain, 11 dB/km one way, density 10, a 1 km box entered at 5 m: 15 m of it before the plate.
  const Scene rainy = load_test_scene(
      dir, scene_yaml(world, "", radar) + particles_yaml("rain", {5, -5, -5}, {1005, 5, 5}, 10.0));
  const double expected_db = 2.0 * 11.0 * 10.0 * 0.015;  // 3.3 dB
  Simulator a(clear), b(rainy);
  size_t matched = 0;
  double worst = 0.0;
  for (int f = 0; f < 3; ++f) {
    const auto pa = a.simulate(f).radar.points;
    const auto pb = b.simulate(f).radar.points;
    for (const RadarPoint& q : pb) {
      if (q.label == kClutter) continue;
      const auto same = std::find_if(pa.begin(), pa.end(), [&](const RadarPoint& p) {
        return std::abs(p.x_m - q.x_m) < 1e-4 && std::abs(p.y_m - q.y_m) < 1e-4 && std::abs(p.z_m - q.z_m) < 1e-4;
      });
      ASSERT_NE(same, pa.end()) << "a plate point of the rainy scene has no clear twin";
      const double loss = same->power_db - q.power_db;
      EXPECT_NEAR(loss, expected_db, 0.01);
      worst = std::max(worst, std::abs(loss - expected_db));
      ++matched;
    }
  }
  EXPECT_GT(matched, 5u);
  std::printf("attenuation: expected %.3f dB, %zu plate points, worst deviation %.5f dB\n", expected_db, matched, worst);
}

TEST(ParticlesRadar, ClutterCellsFireWithProbabilityExpMinusTOverOnePlusC) {
  TempDir dir;
  const Eigen::Vector3d lo(2.9, -0.1, -0.1), hi(3.3, 0.1, 0.1);
  const Scene scene = load_test_scene(dir, scene_yaml("", "", kSilentRadar) + particles_yaml("spray", lo, hi, 1.0));
  const RadarParams& p = scene.sensors.radar.params;
  // The expectation, independently: every cell centre of the preset's grid inside the box.
  const double lambda = 299792458.0 / p.carrier_hz;
  const double eta = std::pow(std::numbers::pi, 5) * 0.93 * 1e4 * 1e-18 / std::pow(lambda, 4);
  const double t_lin = std::pow(10.0, p.threshold_db / 10.0), snr_ref = std::pow(10.0, p.snr_ref_db / 10.0);
  const double daz = deg_to_rad(p.az_bin_deg), del = deg_to_rad(p.el_bin_deg), dr = p.range_bin_m;
  double sum_p = 0.0, sum_var = 0.0;
  size_t cells = 0;
  for (int e = 0; e < p.el_cells(); ++e) {
    const double el = deg_to_rad(-p.fov_el_deg / 2) + (e + 0.5) * del;
    for (int a = 0; a < p.az_cells(); ++a) {
      const double az = deg_to_rad(-p.fov_az_deg / 2) + (a + 0.5) * daz;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      for (int r = 0; r < p.range_cells(); ++r) {
        const double range = p.range_min_m + (r + 0.5) * dr;
        const Eigen::Vector3d c = range * d;
        if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) continue;
        const double inside = range - lo.x() / d.x();  // path inside the box up to the cell
        const double loss_db = 2.0 * 10.0 * inside / 1000.0;
        const double clutter = snr_ref * eta * range * range * std::cos(el) * daz * del * dr * std::pow(10.0 / range, 4) *
                               std::pow(10.0, -loss_db / 10.0);
        const double prob = std::exp(-t_lin / (1.0 + clutter));
        sum_p += prob;
        sum_var += prob * (1.0 - prob);
        ++cells;
      }
    }
  }
  ASSERT_GT(cells, 10u);
  const int frames = 300;
  Simulator simulator(scene);
  size_t observed = 0, simulated_cells = 0;
  for (int f = 0; f < frames; ++f) {
    const SimulatedFrame frame = simulator.simulate(f);
    observed += count_label(frame.radar.points, kClutter);
    simulated_cells += frame.clutter.cells;
    for (const RadarPoint& q : frame.radar.points) {
      ASSERT_EQ(q.label, kClutter);
      EXPECT_EQ(q.instance, 0);
      EXPECT_GE(q.x_m, lo.x() - 1e-3);
      EXPECT_LE(q.x_m, hi.x() + 1e-3);
    }
  }
  EXPECT_EQ(simulated_cells, cells * frames);
  const double expected = frames * sum_p, sigma = std::sqrt(frames * sum_var);
  EXPECT_NEAR(static_cast<double>(observed), expected, 4.0 * sigma);
  std::printf("clutter probability: %zu cells, observed %zu points over %d frames, expected %.1f ± %.1f (1σ)\n", cells,
              observed, frames, expected, sigma);
}

TEST(ParticlesRadar, ClutterRisesWithDensityAndFallsWithRange) {
  TempDir dir;
  const Eigen::Vector3d lo(2, -1.5, -1), hi(10, 1.5, 1);
  const std::string radar = std::string(kSilentRadar) + ", max_points: 200000";
  const int frames = 5;
  size_t previous = 0;
  std::printf("clutter points per frame by density (spray box x 2–10 m):");
  for (double density : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    const Scene scene = load_test_scene(dir, scene_yaml("", "", radar) + particles_yaml("spray", lo, hi, density));
    Simulator simulator(scene);
    size_t count = 0;
    std::vector<size_t> histogram(12, 0);
    for (int f = 0; f < frames; ++f) {
      for (const RadarPoint& q : simulator.simulate(f).radar.points) {
        if (q.label != kClutter) continue;
        ++count;
        histogram[std::min<size_t>(11, static_cast<size_t>(q.range_m))]++;
      }
    }
    std::printf(" %.2f: %.1f", density, static_cast<double>(count) / frames);
    EXPECT_GT(count, previous) << "density " << density;
    previous = count;
    if (density == 1.0) {
      std::printf(" [per 1 m range bin 2..10:");
      for (size_t b = 2; b < 10; ++b) std::printf(" %zu", histogram[b]);
      std::printf("]");
      for (size_t b = 3; b < 10; ++b) EXPECT_LT(histogram[b], histogram[b - 1]) << "bin " << b;
    }
  }
  std::printf("\n");
}

// The car-wash acceptance: radar 1.2 m above the ground, a person standing at 8 m.
const char* kGround = "  - {mesh: assets/primitives/plane.obj, material: ground, transform: {position_m: [20, 0, 0], scale: [60, 40, 1]}}\n";
const char* kPersonAt8 = "  - {model: humanoid, action: stand, position_m: [8, 0, 0], heading_deg: 180}\n";
const char* kRadarAt12 = "  trajectory:\n    - {t_s: 0, position_m: [0, 0, 1.2]}\n";

struct FieldRun {
  double person_points = 0, clutter_points = 0, clutter_within_6m = 0, ms_particles = 0, ms_frame = 0;
};

FieldRun run_field(const TempDir& dir, const std::string& particles, int frames = 10) {
  const Scene scene = load_test_scene(dir, scene_yaml(kGround, kPersonAt8, "", kRadarAt12, frames) + particles);
  Simulator simulator(scene);
  FieldRun run;
  for (int f = 0; f < frames; ++f) {
    const auto start = std::chrono::steady_clock::now();
    const SimulatedFrame frame = simulator.simulate(f);
    run.ms_frame += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    run.ms_particles += 1e3 * frame.timings.particles_s;
    for (const RadarPoint& q : frame.radar.points) {
      if (q.label == kPersonLabel) run.person_points += 1;
      if (q.label == kClutter) {
        run.clutter_points += 1;
        if (q.range_m <= 6.0) run.clutter_within_6m += 1;
      }
    }
  }
  run.person_points /= frames;
  run.clutter_points /= frames;
  run.clutter_within_6m /= frames;
  run.ms_particles /= frames;
  run.ms_frame /= frames;
  return run;
}

TEST(ParticlesRadar, CarWashSprayMakesNearClutterAndKeepsThePerson) {
  TempDir dir;
  const FieldRun clear = run_field(dir, "");
  const FieldRun spray = run_field(dir, particles_yaml("spray", {2, -2, 0}, {6, 2, 3}, 1.0, "[0, 0, -3]"));
  ASSERT_GT(clear.person_points, 10.0);
  EXPECT_EQ(clear.clutter_points, 0.0);
  EXPECT_GT(spray.clutter_points, 10.0);
  EXPECT_GE(spray.clutter_within_6m, 0.95 * spray.clutter_points);
  EXPECT_GE(spray.person_points, 0.8 * clear.person_points);
  std::printf("car wash (spray 2–6 m, person at 8 m, 10 frames): person points/frame clear %.1f, spray %.1f (%.0f %%); "
              "clutter %.1f/frame, %.1f %% within 6 m; frame %.1f ms (clear %.1f ms), particles %.2f ms\n",
              clear.person_points, spray.person_points, 100.0 * spray.person_points / clear.person_points,
              spray.clutter_points, 100.0 * spray.clutter_within_6m / std::max(1.0, spray.clutter_points), spray.ms_frame,
              clear.ms_frame, spray.ms_particles);
}

TEST(ParticlesRadar, DustKeepsThePerson) {
  TempDir dir;
  const FieldRun clear = run_field(dir, "");
  const FieldRun dust = run_field(dir, particles_yaml("dust", {1, -10, 0}, {30, 10, 4}, 1.0));
  ASSERT_GT(clear.person_points, 10.0);
  EXPECT_GE(dust.person_points, 0.9 * clear.person_points);
  std::printf("dust at density 1: person points/frame clear %.1f, dust %.1f (%.0f %%), clutter %.2f/frame\n",
              clear.person_points, dust.person_points, 100.0 * dust.person_points / clear.person_points,
              dust.clutter_points);
}

TEST(ParticlesRadar, ClutterDopplerFollowsTheParticleVelocity) {
  TempDir dir;
  const Scene scene = load_test_scene(
      dir, scene_yaml("", "", std::string(kSilentRadar) + ", max_points: 200000") + particles_yaml("spray", {2, -2, -1}, {6, 2, 1}, 1.0, "[-2, 0.5, 0]"));
  Simulator simulator(scene);
  const Eigen::Vector3d v(-2, 0.5, 0);
  double sum = 0, sum2 = 0, sum_radial = 0;
  size_t n = 0;
  for (int f = 0; f < 5; ++f) {
    for (const RadarPoint& q : simulator.simulate(f).radar.points) {
      ASSERT_EQ(q.label, kClutter);
      const double radial = v.dot(Eigen::Vector3d(q.x_m, q.y_m, q.z_m).normalized());
      const double residual = q.doppler_mps - radial;
      sum += residual;
      sum2 += residual * residual;
      sum_radial += radial;
      ++n;
    }
  }
  ASSERT_GT(n, 200u);
  const double mean = sum / n, spread = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * 2.0 / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(spread, 2.0, 0.15);  // spray: ± 2 m/s
  std::printf("clutter Doppler: %zu points, mean radial particle velocity %.3f m/s, mean residual %.3f m/s, spread %.3f m/s\n",
              n, sum_radial / n, mean, spread);
}

TEST(ParticlesRadar, OneThreadAndTwoThreadsGiveTheSamePoints) {
  TempDir dir;
  const Scene scene = load_test_scene(
      dir, scene_yaml(kGround, kPersonAt8, "", kRadarAt12, 3) + particles_yaml("spray", {2, -2, 0}, {6, 2, 3}, 1.0));
  std::vector<std::vector<RadarPoint>> runs[2];
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    Simulator simulator(scene);
    for (int f = 0; f < 3; ++f) runs[threads - 1].push_back(simulator.simulate(f).radar.points);
  }
  for (int f = 0; f < 3; ++f) {
    ASSERT_EQ(runs[0][f].size(), runs[1][f].size()) << "frame " << f;
    EXPECT_GT(count_label(runs[0][f], kClutter), 0u);
    EXPECT_EQ(std::memcmp(runs[0][f].data(), runs[1][f].data(), runs[0][f].size() * sizeof(RadarPoint)), 0) << "frame " << f;
  }
}

TEST(ParticlesRadar, CarWashSceneTiming) {
  const Scene scene = load_scene(std::string(RADAR4D_SOURCE_DIR) + "/scenes/carwash_spray_stand.yaml");
  Scene clear = scene;
  clear.particles.clear();
  double ms[2] = {0, 0}, particles_ms = 0, clutter = 0, person[2] = {0, 0};
  const int frames = 10;
  for (int which = 0; which < 2; ++which) {
    Simulator simulator(which == 0 ? clear : scene);
    for (int f = 0; f < frames; ++f) {
      const auto start = std::chrono::steady_clock::now();
      const SimulatedFrame frame = simulator.simulate(f);
      ms[which] += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / frames;
      person[which] += static_cast<double>(count_label(frame.radar.points, kPersonLabel)) / frames;
      if (which == 1) {
        particles_ms += 1e3 * frame.timings.particles_s / frames;
        clutter += static_cast<double>(count_label(frame.radar.points, kClutter)) / frames;
      }
    }
  }
  EXPECT_GT(clutter, 0.0);
  std::printf("scenes/carwash_spray_stand.yaml: %.1f ms/frame with spray (volume clutter %.2f ms), %.1f ms without; "
              "clutter %.1f points/frame; person points/frame %.1f clear, %.1f spray\n",
              ms[1], particles_ms, ms[0], clutter, person[0], person[1]);
}

}  // namespace
}  // namespace radar4d::sim
