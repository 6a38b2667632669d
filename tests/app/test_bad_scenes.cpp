// Bad scene files through the CLI, as a user meets them: every file in tests/data/bad_scenes/
// holds one defect and says in its first two lines what the error must be:
//   # expect-line: N        (1-based line the message must name; 0: no line)
//   # expect: <text>        (a substring of the message)
// `radar4d simulate <file> --out DIR` must exit with 2, print exactly one line
// "radar4d: error: <file>[:<line>]: ..." and write nothing (DIR is not created).
// A good scene must run and its resolved scene.yaml must reproduce the same radar.pcd files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

const fs::path kBadScenes = fs::path(RADAR4D_TEST_DATA_DIR) / "bad_scenes";

struct BadScene {
  fs::path file;
  int line = -1;
  std::string expect;
};

BadScene read_expectations(const fs::path& file) {
  BadScene scene;
  scene.file = file;
  const std::vector<std::string> lines = split_lines(read_text(file));
  const std::string line_tag = "# expect-line:", text_tag = "# expect:";
  for (size_t i = 0; i < std::min<size_t>(lines.size(), 2); ++i) {
    const std::string& l = lines[i];
    if (l.rfind(line_tag, 0) == 0) scene.line = std::stoi(l.substr(line_tag.size()));
    if (l.rfind(text_tag, 0) == 0) {
      scene.expect = l.substr(text_tag.size());
      scene.expect.erase(0, scene.expect.find_first_not_of(' '));
      while (!scene.expect.empty() && (scene.expect.back() == ' ' || scene.expect.back() == '\r')) scene.expect.pop_back();
    }
  }
  return scene;
}

std::vector<fs::path> bad_scene_files() { return yaml_files_in(kBadScenes); }

std::string test_name(const ::testing::TestParamInfo<fs::path>& info) { return test_name_of(info.param); }

// Runs simulate on `scene` into a fresh temp folder and checks the bad-input contract.
void expect_rejected(const fs::path& scene, int line, const std::string& expect) {
  const std::string before = read_bytes(scene);
  TempDir tmp;
  const fs::path out = tmp / "out";
  const CommandResult r = run_radar4d("simulate " + quote(scene) + " --out " + quote(out));
  SCOPED_TRACE("stderr:\n" + r.err);

  EXPECT_LT(r.exit_code, 124) << "crashed, hung or was killed";
  EXPECT_EQ(r.exit_code, 2);

  const std::vector<std::string> lines = split_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << "stderr must be exactly one line";
  EXPECT_EQ(r.err.back(), '\n');
  const std::string prefix =
      "radar4d: error: " + scene.string() + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": ";
  EXPECT_EQ(lines[0].rfind(prefix, 0), 0u) << "expected the line to start with '" << prefix << "'";
  EXPECT_NE(lines[0].find(expect), std::string::npos) << "expected the message to contain '" << expect << "'";
  // The message must say something beyond the location.
  EXPECT_GT(lines[0].size(), prefix.size() + 5);

  EXPECT_FALSE(fs::exists(out)) << "bad input must not create the output folder";
  EXPECT_TRUE(list_tree(tmp.path()).empty()) << "bad input must not write any file";
  EXPECT_TRUE(fs::is_empty(tmp.path()));
  EXPECT_EQ(read_bytes(scene), before) << "the input file must not change";
}

class BadSceneTest : public ::testing::TestWithParam<fs::path> {};

TEST_P(BadSceneTest, IsRejectedWithOneClearLineAndNoOutput) {
  const BadScene scene = read_expectations(GetParam());
  ASSERT_GE(scene.line, 0) << GetParam() << " lacks '# expect-line: N' in its first two lines";
  ASSERT_FALSE(scene.expect.empty()) << GetParam() << " lacks '# expect: ...' in its first two lines";
  expect_rejected(scene.file, scene.line, scene.expect);
}

INSTANTIATE_TEST_SUITE_P(Files, BadSceneTest, ::testing::ValuesIn(bad_scene_files()), test_name);

TEST(BadScenes, FolderHoldsEnoughDistinctCases) {
  const auto files = bad_scene_files();
  EXPECT_GE(files.size(), 12u);
  std::vector<std::string> contents;
  for (const auto& f : files) {
    const BadScene s = read_expectations(f);
    EXPECT_GE(s.line, 0) << f;
    EXPECT_FALSE(s.expect.empty()) << f;
    contents.push_back(read_bytes(f));
  }
  std::sort(contents.begin(), contents.end());
  EXPECT_EQ(std::adjacent_find(contents.begin(), contents.end()), contents.end()) << "two bad scenes are identical";
}

TEST(BadScenes, ZeroByteFileIsRejected) {
  TempDir scenes;
  const fs::path scene = scenes / "empty.yaml";
  write_text(scene, "");
  expect_rejected(scene, 0, "expected a mapping");
}

TEST(BadScenes, MissingSceneFileIsRejected) {
  TempDir scenes;
  const fs::path scene = scenes / "no_such_scene.yaml";
  TempDir tmp;
  const CommandResult r = run_radar4d("simulate " + quote(scene) + " --out " + quote(tmp / "out"));
  EXPECT_EQ(r.exit_code, 2);
  const auto lines = split_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0], "radar4d: error: " + scene.string() + ": no such file");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

// A good scene runs, and its resolved scene.yaml is a scene that gives the same radar output.
TEST(GoodScene, RunsAndResolvedSceneRoundTrips) {
  TempDir tmp;
  const fs::path scene = tmp / "yard_demo.yaml";
  fs::copy_file(fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "yard_demo.yaml", scene);
  const fs::path out1 = tmp / "run1";
  const CommandResult r1 = run_radar4d("simulate " + quote(scene) + " --out " + quote(out1) + " --frames 2");
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_EQ(r1.err.find("error"), std::string::npos) << r1.err;
  for (const char* f : {"frames/000000/radar.pcd", "frames/000000/frame.json", "frames/000001/radar.pcd",
                        "frames/000001/frame.json", "scene.yaml"}) {
    EXPECT_TRUE(fs::is_regular_file(out1 / f)) << f;
    EXPECT_GT(fs::file_size(out1 / f), 0u) << f;
  }
  EXPECT_FALSE(fs::exists(out1 / "frames" / "000002")) << "--frames 2 must write two frames";
  const std::vector<std::string> frames1 = list_tree(out1 / "frames");

  // The resolved scene, run with no flags (its frames and seed are filled in).
  const fs::path out2 = tmp / "run2";
  const CommandResult r2 = run_radar4d("simulate " + quote(out1 / "scene.yaml") + " --out " + quote(out2));
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(list_tree(out2 / "frames"), frames1);
  for (const char* f : {"frames/000000/radar.pcd", "frames/000001/radar.pcd"}) {
    ASSERT_TRUE(fs::is_regular_file(out2 / f)) << f;
    EXPECT_TRUE(read_bytes(out1 / f) == read_bytes(out2 / f)) << f << " differs when run from the resolved scene";
  }
  // Resolving a resolved scene changes nothing.
  EXPECT_EQ(read_bytes(out2 / "scene.yaml"), read_bytes(out1 / "scene.yaml"));
}

}  // namespace
}  // namespace radar4d::testing
