// People as the radar sees them: micro-Doppler of a walker, a still stander, the RCS of an
// adult, lying poses, exact per-vertex velocities, and the third-party rigged and keyframed
// meshes of assimp-testmodels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/simulator.hpp"
#include "tests/sim/sim_test_scenes.hpp"

namespace radar4d::sim {
namespace {

using testing::TempDir;
using testing::load_test_scene;
using testing::scene_yaml;

double percentile(std::vector<double> values, double fraction) {
  std::sort(values.begin(), values.end());
  const double position = fraction * static_cast<double>(values.size() - 1);
  const auto below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

// Doppler of every point of person `instance` over `frames` frames.
std::vector<double> person_dopplers(Simulator& simulator, int frames, std::uint16_t instance = 1) {
  std::vector<double> dopplers;
  for (int f = 0; f < frames; ++f) {
    for (const RadarPoint& p : simulator.simulate(f).radar.points) {
      if (p.instance == instance) dopplers.push_back(p.doppler_mps);
    }
  }
  return dopplers;
}

const char* kGround = "  - {mesh: assets/primitives/plane.obj, material: ground, transform: {position_m: [20, 0, 0], scale: [60, 40, 1]}}\n";
// The radar 1.2 m above the ground, level.
const char* kRadarAtChestHeight = "  trajectory:\n    - {t_s: 0, position_m: [0, 0, 1.2]}\n";

TEST(PeopleRadar, AWalkerShowsMicroDopplerAndAStanderDoesNot) {
  TempDir dir;
  // Walking straight at the radar at 1.4 m/s, from 9 m to 4.8 m over 3 s.
  const Scene walking = load_test_scene(
      dir, scene_yaml(kGround,
                      "  - model: humanoid\n    action: walk\n    path:\n"
                      "      - {t_s: 0, position_m: [9, 0, 0]}\n      - {t_s: 3, position_m: [4.8, 0, 0]}\n",
                      "", kRadarAtChestHeight));
  Simulator walker(walking);
  const std::vector<double> walk = person_dopplers(walker, 25);
  ASSERT_GT(walk.size(), 100u);
  const double walk_spread = percentile(walk, 0.95) - percentile(walk, 0.05);
  EXPECT_GE(walk_spread, 1.5) << "P5 " << percentile(walk, 0.05) << " P95 " << percentile(walk, 0.95);
  EXPECT_NEAR(percentile(walk, 0.5), -1.4, 0.4);  // the torso approaches at the path speed

  const Scene standing = load_test_scene(
      dir, scene_yaml(kGround, "  - {model: humanoid, action: stand, position_m: [7, 0, 0], heading_deg: 180}\n", "",
                      kRadarAtChestHeight));
  Simulator stander(standing);
  const std::vector<double> stand = person_dopplers(stander, 25);
  ASSERT_GT(stand.size(), 100u);
  const double stand_spread = percentile(stand, 0.95) - percentile(stand, 0.05);
  EXPECT_LT(stand_spread, 0.3) << "P5 " << percentile(stand, 0.05) << " P95 " << percentile(stand, 0.95);
  std::printf("Doppler spread (P95 - P5): walking %.2f m/s over %zu points, standing %.2f m/s over %zu points\n",
              walk_spread, walk.size(), stand_spread, stand.size());
}

TEST(PeopleRadar, AStandingAdultAtTenMetresGivesPointsAndAPlausibleRcs) {
  TempDir dir;
  const Scene scene = load_test_scene(
      dir, scene_yaml(kGround, "  - {model: humanoid, height_m: 1.78, action: stand, position_m: [10, 0, 0], heading_deg: 180}\n",
                      "", kRadarAtChestHeight));
  Simulator simulator(scene);
  for (int f = 0; f < 10; ++f) {
    size_t points = 0;
    double rcs_m2 = 0;
    for (const RadarPoint& p : simulator.simulate(f).radar.points) {
      if (p.label != static_cast<std::uint16_t>(PointLabel::kPerson)) continue;
      EXPECT_EQ(p.instance, 1);
      ++points;
      rcs_m2 += std::pow(10.0, p.rcs_dbsm / 10.0);
    }
    const double rcs_dbsm = 10.0 * std::log10(rcs_m2);
    EXPECT_GE(points, 5u) << "frame " << f;
    EXPECT_GE(rcs_dbsm, -10.0) << "frame " << f;
    EXPECT_LE(rcs_dbsm, 0.0) << "frame " << f;
    std::printf("frame %d: %zu person points, summed RCS %.1f dBsm\n", f, points, rcs_dbsm);
  }
}

TEST(PeopleRadar, LyingPeopleAreLow) {
  TempDir dir;
  for (const char* action : {"lie", "lie_prone", "lie_side"}) {
    const Scene scene = load_test_scene(
        dir, scene_yaml(kGround, std::string("  - {model: humanoid, height_m: 1.8, action: ") + action +
                                     ", position_m: [8, 0, 0], heading_deg: 90}\n",
                        "", kRadarAtChestHeight));
    Simulator simulator(scene);
    size_t points = 0;
    for (int f = 0; f < 5; ++f) {
      for (const RadarPoint& p : simulator.simulate(f).radar.points) points += p.instance == 1;
      const WorldBox& box = simulator.world().person_box(0);
      EXPECT_LT(box.max_m.z() - box.min_m.z(), 0.45) << action;
      EXPECT_NEAR(box.min_m.z(), 0.0, 0.02) << action << ": rests on the ground";
      EXPECT_GT(box.max_m.y() - box.min_m.y(), 1.0) << action << ": stretched out along the heading";
    }
    EXPECT_GT(points, 0u) << action << ": the radar still sees a lying person";
    const WorldBox& box = simulator.world().person_box(0);
    std::printf("%-9s box %.2f x %.2f x %.2f m (height %.3f m), %zu points in 5 frames\n", action,
                box.max_m.x() - box.min_m.x(), box.max_m.y() - box.min_m.y(), box.max_m.z() - box.min_m.z(),
                box.max_m.z() - box.min_m.z(), points);
  }
}

// World velocities of every vertex against a finite difference of the posed world positions.
void expect_velocities_match_positions(const std::string& action, double speed_mps) {
  TempDir dir;
  const double end = 10.0 / speed_mps;
  const Scene scene = load_test_scene(
      dir, scene_yaml("", "  - model: humanoid\n    action: " + action + "\n    path:\n"
                              "      - {t_s: 0, position_m: [12, 2, 0]}\n      - {t_s: " + std::to_string(end) +
                              ", position_m: [2, 2, 0]}\n"));
  World world(scene, {});
  // 1 ms: float world positions (~10 m, ulp ~1 µm) then give ~0.5 mm/s of difference noise.
  const double h = 1e-3;
  for (const double t : {0.35, 0.8, 1.27}) {
    world.pose(t - h);
    const std::vector<Eigen::Vector3f> before(world.person_world_vertices(0).begin(), world.person_world_vertices(0).end());
    world.pose(t + h);
    const std::vector<Eigen::Vector3f> after(world.person_world_vertices(0).begin(), world.person_world_vertices(0).end());
    world.pose(t);
    const auto velocity = world.person_world_velocities(0);
    size_t checked = 0;
    double worst = 0, fastest = 0;
    for (size_t v = 0; v < velocity.size(); ++v) {
      const Eigen::Vector3d difference = (after[v] - before[v]).cast<double>() / (2 * h);
      fastest = std::max(fastest, difference.norm());
      if (difference.norm() < 0.3) continue;  // float positions: relative error is meaningless near rest
      worst = std::max(worst, (velocity[v].cast<double>() - difference).norm() / difference.norm());
      ++checked;
    }
    EXPECT_GT(checked, velocity.size() / 2) << action;
    EXPECT_LT(worst, 0.01) << action << " at t = " << t;
    EXPECT_GT(fastest, 1.5 * speed_mps) << action << ": a swinging foot outruns the body";
  }
}

TEST(PeopleRadar, VertexVelocitiesAreTheDerivativeOfPositions) {
  expect_velocities_match_positions("walk", 1.4);
  expect_velocities_match_positions("run", 3.0);
}

TEST(PeopleRadar, ADummyHoldsItsPoseAndMovesOnlyWithItsPath) {
  TempDir dir;
  const Scene scene = load_test_scene(
      dir, scene_yaml("", "  - model: humanoid\n    kind: dummy\n    action: walk\n    path:\n"
                          "      - {t_s: 0, position_m: [8, 0, 0]}\n      - {t_s: 10, position_m: [8, 10, 0]}\n"));
  World world(scene, {});
  world.pose(0.3);
  for (const auto& v : world.person_world_velocities(0)) EXPECT_LT((v - Eigen::Vector3f(0, 1, 0)).norm(), 1e-5f);
  const std::vector<Eigen::Vector3f> a(world.person_world_vertices(0).begin(), world.person_world_vertices(0).end());
  world.pose(0.8);
  const auto b = world.person_world_vertices(0);
  for (size_t v = 0; v < a.size(); ++v) EXPECT_LT((b[v] - a[v] - Eigen::Vector3f(0, 0.5f, 0)).norm(), 1e-4f);
}

TEST(PeopleRadar, ThirdPartyRiggedAndKeyframedMeshesAreSeenAndAnimate) {
  TempDir dir;
  // The X figure is authored Y-up with its origin at the pelvis; the MD2 figure Z-up in Quake
  // units (about an inch) with its origin near the waist.
  const Scene scene = load_test_scene(
      dir, scene_yaml(kGround,
                      "  - {model: /usr/share/assimp/models/X/BCN_Epileptic.X, action: Epileptisch, rpy_deg: [90, 0, 0],"
                      " position_m: [7, -1.2, 1.03], heading_deg: 180}\n"
                      "  - {model: /usr/share/assimp/models/MD2/sydney.md2, action: run, scale: 0.032,"
                      " position_m: [7, 1.2, 0.78], heading_deg: 180}\n",
                      "", kRadarAtChestHeight));
  Simulator simulator(scene);
  const WorldBox& x_box = simulator.world().person_box(0);
  EXPECT_NEAR(x_box.min_m.z(), 0.0, 0.15) << "the X figure stands on the ground";
  EXPECT_NEAR(x_box.max_m.z() - x_box.min_m.z(), 1.8, 0.25);
  // Quake's run cycle never plants the feet at the stand height: only check the size.
  const WorldBox& md2_box = simulator.world().person_box(1);
  EXPECT_GT(md2_box.max_m.z() - md2_box.min_m.z(), 1.3);
  EXPECT_LT(md2_box.max_m.z() - md2_box.min_m.z(), 1.9);
  const std::vector<double> x_figure = person_dopplers(simulator, 10, 1);
  const std::vector<double> md2_figure = person_dopplers(simulator, 10, 2);
  EXPECT_GE(x_figure.size(), 30u);
  EXPECT_GE(md2_figure.size(), 30u);
  // Both stand in place: any Doppler comes from their animation.
  EXPECT_GT(percentile(x_figure, 0.95) - percentile(x_figure, 0.05), 0.2);
  EXPECT_GT(percentile(md2_figure, 0.95) - percentile(md2_figure, 0.05), 0.2);
}

TEST(PeopleRadar, AStaticMeshPersonStandsAndIsSeen) {
  TempDir dir;
  // The static mannequin (OBJ, 1 m tall, no skeleton): only `stand`, its rest pose.
  const Scene scene = load_test_scene(
      dir, scene_yaml(kGround, "  - {model: assets/people/mannequin.obj, scale: 1.75, position_m: [8, 0, 0], heading_deg: 180}\n",
                      "", kRadarAtChestHeight));
  Simulator simulator(scene);
  EXPECT_EQ(simulator.world().person_motion(0).kind, Motion::Kind::kRest);
  const std::vector<double> dopplers = person_dopplers(simulator, 5);
  EXPECT_GE(dopplers.size(), 25u);
  for (double d : dopplers) EXPECT_LT(std::abs(d), 0.2);
}

}  // namespace
}  // namespace radar4d::sim
