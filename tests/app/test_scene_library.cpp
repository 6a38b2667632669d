// The scene library in scenes/: every scene simulates a few frames through the CLI (one test
// per scene, found at run time), and together they cover the paper's conditions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>

#include "sim/scene/scene_loader.hpp"
#include "sim/scene/sweep_file.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = fs::path(RADAR4D_SOURCE_DIR) / "scenes";

std::vector<fs::path> library_scenes() { return yaml_files_in(kScenes); }

std::string test_name(const ::testing::TestParamInfo<fs::path>& info) { return test_name_of(info.param); }

class LibraryScene : public ::testing::TestWithParam<fs::path> {};

// The sanitized build (RADAR4D_SANITIZE) looks here for memory errors in what each scene has
// (its meshes, people, particles, materials), which its first frame runs through; a frame takes
// about 2 s there, and the frame-to-frame paths run sanitized in test_generate, test_determinism
// and test_run. So it simulates one frame, and the main build three.
#ifdef RADAR4D_SANITIZED_TESTS
constexpr int kLibraryFrames = 1;
#else
constexpr int kLibraryFrames = 3;
#endif

TEST_P(LibraryScene, SimulatesAFewFrames) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  const CommandResult r =
      run_radar4d("simulate " + quote(GetParam()) + " --out " + quote(out) + " --frames " + std::to_string(kLibraryFrames));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const sim::Scene scene = sim::load_scene(GetParam().string());
  auto frame_dir = [&](int frame) {
    char name[8];
    std::snprintf(name, sizeof name, "%06d", frame);
    return out / "frames" / name;
  };
  for (int frame = 0; frame < kLibraryFrames; ++frame) {
    for (const char* file : {"radar.pcd", "camera.png", "thermal.png", "labels.png", "frame.json"}) {
      EXPECT_TRUE(fs::is_regular_file(frame_dir(frame) / file)) << frame_dir(frame) / file;
    }
  }
  EXPECT_FALSE(fs::exists(frame_dir(kLibraryFrames))) << "more frames than asked for";
  for (const char* tag : {"environment", "motion", "action"}) {
    EXPECT_TRUE(scene.tags.count(tag)) << GetParam().filename() << " lacks the tag '" << tag << "'";
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, LibraryScene, ::testing::ValuesIn(library_scenes()), test_name);

double horizontal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).head<2>().norm(); }

TEST(SceneLibrary, CoversThePapersConditions) {
  const auto files = library_scenes();
  EXPECT_GE(files.size(), 16u);
  std::set<std::string> environments, motions, actions, visibilities;
  bool dummy = false, lying = false, far = false, group = false;
  const std::string readme = read_bytes(kScenes / "README.md");
  for (const auto& file : files) {
    EXPECT_NE(readme.find("`" + file.filename().string() + "`"), std::string::npos)
        << "scenes/README.md does not list " << file.filename();
    const sim::Scene scene = sim::load_scene(file.string());
    if (scene.tags.count("environment")) environments.insert(scene.tags.at("environment"));
    if (scene.tags.count("motion")) motions.insert(scene.tags.at("motion"));
    if (scene.tags.count("visibility")) visibilities.insert(scene.tags.at("visibility"));
    const Eigen::Vector3d ego = scene.ego.at(0.0).position_m;
    group = group || scene.people.size() >= 3;
    for (const auto& person : scene.people) {
      actions.insert(person.action);
      dummy = dummy || person.kind == sim::PersonKind::kDummy;
      lying = lying || person.action.rfind("lie", 0) == 0;
      for (const auto& key : person.path.keys()) {
        const double d = horizontal_distance(key.position_m, ego);
        far = far || (d >= 30 && d <= 40);
      }
    }
  }
  for (const char* e : {"mine", "carwash", "tent", "forest"}) EXPECT_TRUE(environments.count(e)) << e;
  for (const char* m : {"stationary", "ego-motion"}) EXPECT_TRUE(motions.count(m)) << m;
  for (const char* a : {"stand", "walk", "run", "crouch", "climb"}) EXPECT_TRUE(actions.count(a)) << a;
  for (const char* v : {"clear", "dust", "mist", "smoke", "spray"}) EXPECT_TRUE(visibilities.count(v)) << v;
  EXPECT_TRUE(dummy) << "no scene has a dummy";
  EXPECT_TRUE(lying) << "no scene has a person lying down";
  EXPECT_TRUE(far) << "no scene has a person 30-40 m away";
  EXPECT_TRUE(group) << "no scene has a group of 3 or more";
}

// Each X_clear.yaml is X.yaml without its particles: same seed, people and rig, visibility clear,
// and in X's split group, so that a dataset never trains on one of the two while testing the other.
TEST(SceneLibrary, EachClearReferenceIsItsParticleSceneWithoutTheParticles) {
  int references = 0;
  for (const auto& file : library_scenes()) {
    const std::string stem = file.stem().string();
    if (stem.size() < 6 || stem.substr(stem.size() - 6) != "_clear") continue;
    ++references;
    const fs::path sibling = file.parent_path() / (stem.substr(0, stem.size() - 6) + ".yaml");
    ASSERT_TRUE(fs::is_regular_file(sibling)) << file.filename() << " has no particle scene " << sibling.filename();
    const sim::Scene clear = sim::load_scene(file.string()), foggy = sim::load_scene(sibling.string());
    EXPECT_TRUE(clear.particles.empty()) << file.filename();
    EXPECT_FALSE(foggy.particles.empty()) << sibling.filename();
    EXPECT_EQ(clear.tags.at("visibility"), "clear") << file.filename();
    EXPECT_NE(foggy.tags.at("visibility"), "clear") << sibling.filename();
    EXPECT_EQ(clear.seed, foggy.seed) << file.filename();
    EXPECT_EQ(clear.tags.at("group"), sibling.stem().string()) << file.filename();
    EXPECT_EQ(foggy.tags.count("group"), 0u) << sibling.filename() << " is its own group";
    EXPECT_EQ(clear.people.size(), foggy.people.size()) << file.filename();
    EXPECT_EQ(clear.world.size(), foggy.world.size()) << file.filename();
  }
  EXPECT_GE(references, 4);
}

// The training variations (assets/models/training/): no point names a split group, so
// `generate` puts each sweep's points in one group named after the sweep, apart from its base
// scene's (their bases name none), and every point keeps the base's other tags, which
// `--stratify` and `eval --by` read.
TEST(SceneLibrary, TrainingVariationsAreEachASplitGroupAndKeepTheirBasesTags) {
  const auto sweeps = yaml_files_in(fs::path(RADAR4D_SOURCE_DIR) / "assets" / "models" / "training");
  ASSERT_GE(sweeps.size(), 5u);
  for (const auto& file : sweeps) {
    const sim::Sweep sweep = sim::load_sweep(file.string());
    const sim::Scene base = sim::load_scene(sweep.base.string());
    EXPECT_EQ(base.tags.count("group"), 0u) << sweep.base.filename();
    ASSERT_FALSE(sweep.points.empty()) << file.filename();
    for (std::size_t p = 0; p < sweep.points.size(); ++p) {
      const sim::Scene point = sim::load_scene_from_text(sweep.points[p].scene_yaml, sim::point_label(sweep, p),
                                                         sweep.base.parent_path());
      EXPECT_EQ(point.tags.count("group"), 0u) << sim::point_label(sweep, p);
      for (const char* tag : {"environment", "motion", "visibility", "action"}) {
        EXPECT_EQ(point.tags.at(tag), base.tags.at(tag)) << sim::point_label(sweep, p) << ": " << tag;
      }
    }
  }
}

}  // namespace
}  // namespace radar4d::testing
