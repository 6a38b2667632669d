// The scene loader on good input: values land where they belong, defaults fill the rest, the
// resolved scene reads back to the same scene, and mesh material names map onto the table.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "sim/scene/scene_loader.hpp"
#include "tests/support/test_support.hpp"

namespace radar4d::sim {
namespace {

using testing::TempDir;
using testing::write_text;

const char* kScene = R"(version: 1
name: loader_case
seed: 42
frames: 3
frame_rate_hz: 20
ambient_c: 8
tags: {environment: mine, motion: ego-motion}
materials:
  shotcrete: {reflectivity: 0.15}
  rubber: {reflectivity: 0.05, specular_fraction: 0.2, specular_exponent: 8, emissivity: 0.93}
world:
  - mesh: plate.obj
    material: rock
    transform: {position_m: [10, 1, 0], rpy_deg: [0, 0, 90], scale: [2, 3, 4]}
  - mesh: assets/primitives/box.obj
ego:
  trajectory:
    - {t_s: 0, position_m: [0, 0, 0]}
    - {t_s: 2, position_m: [4, 0, 0], rpy_deg: [0, 0, 10]}
sensors:
  radar:
    preset: hugin-a3
    mount: {position_m: [0.5, 0, 1.6]}
    max_points: 1234
    speckle: false
    range_max_m: 30
  thermal: {width_px: 320, height_px: 256, hfov_deg: 40}
people:
  - model: humanoid
    height_m: 1.6
    path:
      - {t_s: 0, position_m: [12, -3, 0]}
      - {t_s: 4, position_m: [12, 3, 0]}
  - model: humanoid
    kind: dummy
    position_m: [20, 1, 0]
    heading_deg: 30
particles:
  - type: spray
    box_m: {min: [3, -6, 0], max: [6, 6, 4]}
    density: 0.5
    velocity_mps: [0, 0, -3]
)";

Scene load(const TempDir& dir, const std::string& text) {
  write_text(dir / "plate.obj", testing::plate_obj(1, 1, "concrete"));
  write_text(dir / "scene.yaml", text);
  return load_scene((dir / "scene.yaml").string());
}

TEST(SceneLoader, ReadsEveryKeyAndFillsDefaults) {
  TempDir dir;
  const Scene scene = load(dir, kScene);
  EXPECT_EQ(scene.name, "loader_case");
  EXPECT_EQ(scene.seed, 42u);
  EXPECT_EQ(scene.frames, 3);
  EXPECT_DOUBLE_EQ(scene.frame_rate_hz, 20);
  EXPECT_DOUBLE_EQ(scene.frame_time_s(3), 0.15);
  EXPECT_EQ(scene.tags.at("environment"), "mine");
  EXPECT_DOUBLE_EQ(scene.materials.at(*scene.materials.find("shotcrete")).reflectivity, 0.15);
  EXPECT_DOUBLE_EQ(scene.materials.at(*scene.materials.find("shotcrete")).specular_fraction, 0.1);  // kept
  EXPECT_DOUBLE_EQ(scene.materials.at(*scene.materials.find("rubber")).emissivity, 0.93);
  ASSERT_EQ(scene.world.size(), 2u);
  EXPECT_EQ(scene.materials.at(scene.world[0].default_material).name, "rock");
  EXPECT_EQ(scene.materials.at(scene.world[1].default_material).name, "concrete");  // the default
  EXPECT_TRUE(scene.world[0].transform.scale.isApprox(Eigen::Vector3d(2, 3, 4)));
  EXPECT_EQ(scene.world[0].line, 12);
  EXPECT_EQ(scene.world[1].mesh.filename(), "box.obj");
  EXPECT_TRUE(scene.ego.at(1.0).velocity_mps.isApprox(Eigen::Vector3d(2, 0, 0)));
  const RadarParams& radar = scene.sensors.radar.params;
  EXPECT_EQ(radar.max_points, 1234);
  EXPECT_FALSE(radar.speckle);
  EXPECT_DOUBLE_EQ(radar.range_max_m, 30);
  EXPECT_DOUBLE_EQ(radar.range_min_m, 0.5);  // from the preset
  EXPECT_DOUBLE_EQ(radar.threshold_db, 13);
  EXPECT_EQ(scene.sensors.thermal.width_px, 320);
  EXPECT_EQ(scene.sensors.camera.width_px, 640);  // defaults
  EXPECT_DOUBLE_EQ(scene.sensors.camera.hfov_deg, 60);
  ASSERT_EQ(scene.people.size(), 2u);
  EXPECT_TRUE(scene.people[0].builtin);
  // height_m 1.6 scales the 1.75 m humanoid.
  EXPECT_TRUE(scene.people[0].model_transform.scale.isApprox(Eigen::Vector3d::Constant(1.6 / kBuiltinHumanoidHeight_m)));
  EXPECT_NEAR(scene.people[0].path.at(2.0).heading_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(scene.people[1].kind, PersonKind::kDummy);
  EXPECT_NEAR(*scene.people[1].path.fixed_heading_rad(), 30 * M_PI / 180, 1e-12);
  ASSERT_EQ(scene.particles.size(), 1u);
  EXPECT_EQ(scene.particles[0].type, ParticleType::kSpray);
  EXPECT_DOUBLE_EQ(scene.particles[0].density, 0.5);
}

TEST(SceneLoader, TheResolvedSceneReadsBackToTheSameScene) {
  TempDir dir;
  const Scene scene = load(dir, kScene);
  const std::string resolved = resolved_scene_yaml(scene);
  write_text(dir / "resolved.yaml", resolved);
  const Scene again = load_scene((dir / "resolved.yaml").string());
  EXPECT_EQ(resolved_scene_yaml(again), resolved);
  EXPECT_NE(resolved.find("max_points: 1234"), std::string::npos);
  EXPECT_NE(resolved.find("threshold_db: 13"), std::string::npos);  // defaults are written out
}

TEST(SceneLoader, ErrorsNameTheFileAndLine) {
  TempDir dir;
  std::string text = kScene;
  text.replace(text.find("frame_rate_hz: 20"), 17, "frame_rate: 20");
  try {
    load(dir, text);
    FAIL() << "accepted an unknown key";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "scene.yaml").string());
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(e.detail().find("unknown key 'frame_rate'"), std::string::npos) << e.detail();
  }
}

// yaml-cpp 0.7's LoadAll never returns on a document that starts with a ',' (it yields the same
// empty document forever); tests/fuzz/fuzz_scene found it. Refused at the comma's line.
TEST(SceneLoader, AStrayCommaIsAnErrorAtItsLineNotAHang) {
  TempDir dir;
  for (const auto& [text, line] :
       {std::pair{std::string(","), 1}, std::pair{std::string("# comment\n    ,abel: f\n"), 2},
        std::pair{",\n" + std::string(kScene), 1}}) {
    try {
      load(dir, text);
      FAIL() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(e.detail().find("invalid YAML: unexpected ','"), std::string::npos) << e.what();
    }
  }
}

TEST(SceneLoader, SeedsSpanTheFullUnsignedRange) {
  TempDir dir;
  std::string text = kScene;
  text.replace(text.find("seed: 42"), 8, "seed: 18446744073709551615");
  EXPECT_EQ(load(dir, text).seed, 18446744073709551615ULL);
}

TEST(Materials, MeshMaterialNamesMapOntoTheTable) {
  const MaterialTable table = MaterialTable::defaults();
  EXPECT_EQ(table.at(*table.resolve_mesh_material("Skin.001")).name, "skin");
  EXPECT_EQ(table.at(*table.resolve_mesh_material("wall-CONCRETE")).name, "concrete");
  EXPECT_EQ(table.at(*table.resolve_mesh_material("metal_rusty_2")).name, "metal");
  EXPECT_FALSE(table.resolve_mesh_material("Material.001").has_value());
  EXPECT_FALSE(table.resolve_mesh_material("").has_value());
  for (const char* name : {"concrete", "shotcrete", "rock", "metal", "skin", "clothing", "vegetation", "water", "wet",
                           "fabric", "ground", "gravel", "dummy"}) {
    EXPECT_TRUE(table.find(name).has_value()) << name;
  }
  EXPECT_DOUBLE_EQ(table.at(*table.find("metal")).specular_exponent, 200);
  EXPECT_DOUBLE_EQ(table.at(*table.find("water")).ambient_offset_k, -2);
}

}  // namespace
}  // namespace radar4d::sim
