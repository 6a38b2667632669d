// `radar4d golden check|update` as a user meets it: bad input exits with 2 and one error line
// (missing or bad case.yaml, missing expected.png, an unknown case, update under CI=true), and
// a whole round trip on a copy of the labels case (no GL needed): update creates expected.png,
// check passes, a changed expected.png fails with the artifacts and exit code 1.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

const fs::path kGolden = fs::path(RADAR4D_SOURCE_DIR) / "tests" / "golden";

// `radar4d <args>` with environment assignments in front ("CI=true", "-u CI").
CommandResult run_with_env(const std::string& env, const std::string& args) {
  return run_command("env " + env + " " + radar4d_command(args, 300));
}

// A cases folder holding a copy of one committed case (case.yaml and its scene files), without
// expected.png unless asked.
fs::path copy_case(const TempDir& dir, const std::string& name, bool with_expected = false) {
  const fs::path to = dir / "cases" / name;
  fs::create_directories(to);
  for (const auto& entry : fs::directory_iterator(kGolden / name)) {
    if (!with_expected && entry.path().filename() == "expected.png") continue;
    fs::copy_file(entry.path(), to / entry.path().filename());
  }
  return dir / "cases";
}

void expect_one_error_line(const CommandResult& r, const std::string& contains) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  const auto lines = split_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("radar4d: error: ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find(contains), std::string::npos) << lines[0];
}

TEST(GoldenCli, UpdateIsRefusedWithCiTrue) {
  TempDir dir;
  const fs::path cases = copy_case(dir, "labels");
  const CommandResult r = run_with_env("CI=true", "golden update " + quote(cases));
  expect_one_error_line(r, "CI=true");
  EXPECT_FALSE(fs::exists(cases / "labels" / "expected.png"));
  // check is what CI runs, and it is not refused (here it fails on the missing image instead).
  EXPECT_EQ(run_with_env("CI=true", "golden check " + quote(cases)).err.find("CI=true"), std::string::npos);
}

TEST(GoldenCli, MissingExpectedImageSaysRunUpdate) {
  TempDir dir;
  const fs::path cases = copy_case(dir, "labels");
  const CommandResult r = run_radar4d("golden check " + quote(cases) + " --artifacts " + quote(dir / "artifacts"));
  expect_one_error_line(r, (cases / "labels" / "expected.png").string() + ": no expected image yet (run radar4d golden update");
  EXPECT_FALSE(fs::exists(dir / "artifacts"));
}

TEST(GoldenCli, BadCaseYamlIsOneLineWithFileAndLine) {
  TempDir dir;
  const fs::path cases = copy_case(dir, "labels", true);
  write_text(cases / "labels" / "case.yaml", "scene: scene.yaml\nframes: 3\noutput: labels\ntolerence: {threshold: 1}\n");
  expect_one_error_line(run_radar4d("golden check " + quote(cases)),
                        (cases / "labels" / "case.yaml").string() + ":4: unknown key 'tolerence'");
  write_text(cases / "labels" / "case.yaml", "scene: scene.yaml\nframes: [3\n");
  expect_one_error_line(run_radar4d("golden check " + quote(cases)), (cases / "labels" / "case.yaml").string() + ":");
  fs::remove(cases / "labels" / "case.yaml");
  expect_one_error_line(run_radar4d("golden check " + quote(cases)),
                        (cases / "labels" / "case.yaml").string() + ": no such file");
}

TEST(GoldenCli, BadUsage) {
  TempDir dir;
  const fs::path cases = copy_case(dir, "labels", true);
  expect_one_error_line(run_radar4d("golden"), "mode");
  expect_one_error_line(run_radar4d("golden verify " + quote(cases)), "verify");
  expect_one_error_line(run_radar4d("golden check " + quote(cases) + " --case nope"), "no such golden case (cases in");
  expect_one_error_line(run_radar4d("golden check " + quote(dir / "nowhere")), "no such folder");
  write_text(cases / "labels" / "expected.png", "not a png");
  expect_one_error_line(run_radar4d("golden check " + quote(cases)), "expected.png: not a PNG file");
}

TEST(GoldenCli, UpdateThenCheckThenAChangedImageFails) {
  TempDir dir;
  const fs::path cases = copy_case(dir, "labels");
  const fs::path artifacts = dir / "artifacts";
  const CommandResult update = run_with_env("-u CI", "golden update " + quote(cases));
  ASSERT_EQ(update.exit_code, 0) << update.out << update.err;
  EXPECT_NE(update.out.find("UPDATED labels"), std::string::npos) << update.out;
  ASSERT_TRUE(fs::exists(cases / "labels" / "expected.png"));
  const CommandResult again = run_with_env("-u CI", "golden update " + quote(cases));
  EXPECT_NE(again.out.find("UNCHANGED labels"), std::string::npos) << again.out;

  // Checked against the committed golden: the same pins give the same pixels.
  fs::copy_file(kGolden / "labels" / "expected.png", cases / "labels" / "expected.png", fs::copy_options::overwrite_existing);

  const CommandResult pass = run_radar4d("golden check " + quote(cases) + " --artifacts " + quote(artifacts));
  ASSERT_EQ(pass.exit_code, 0) << pass.out << pass.err;
  EXPECT_NE(pass.out.find("PASS labels: identical"), std::string::npos) << pass.out;
  EXPECT_NE(pass.out.find("fingerprint: gl: "), std::string::npos) << pass.out;
  const auto metrics = nlohmann::json::parse(read_text(artifacts / "labels" / "metrics.json"));
  EXPECT_EQ(metrics["passed"], true);
  for (const char* key : {"gl", "embree", "opencv", "assimp", "libtorch"}) {
    EXPECT_TRUE(metrics["fingerprint"].contains(key)) << key;
  }
  EXPECT_NE(metrics["fingerprint"]["embree"].get<std::string>().find("isa avx2"), std::string::npos) << metrics.dump();
  EXPECT_EQ(metrics["fingerprint"]["libtorch"], "not linked");
  EXPECT_FALSE(fs::exists(artifacts / "labels" / "compare.png"));

  // The defaults: cases in tests/golden and artifacts in out/golden, under the current folder.
  fs::create_directories(dir / "work" / "tests");
  fs::copy(cases, dir / "work" / "tests" / "golden", fs::copy_options::recursive);
  const CommandResult here = run_command("cd " + quote(dir / "work") + " && " + quote(RADAR4D_BINARY) + " golden check");
  ASSERT_EQ(here.exit_code, 0) << here.out << here.err;
  EXPECT_TRUE(fs::exists(dir / "work" / "out" / "golden" / "labels" / "metrics.json"));

  // Another image of the same size and type (the thermal golden) as the expected labels: fails.
  fs::copy_file(kGolden / "thermal" / "expected.png", cases / "labels" / "expected.png",
                fs::copy_options::overwrite_existing);
  const CommandResult fail = run_radar4d("golden check " + quote(cases) + " --artifacts " + quote(artifacts));
  EXPECT_EQ(fail.exit_code, 1) << fail.out << fail.err;
  EXPECT_NE(fail.out.find("FAIL labels: "), std::string::npos) << fail.out;
  EXPECT_NE(fail.out.find((artifacts / "labels" / "compare.png").string()), std::string::npos) << fail.out;
  for (const char* file : {"actual.png", "expected.png", "diff.png", "compare.png", "metrics.json"}) {
    EXPECT_TRUE(fs::exists(artifacts / "labels" / file)) << file;
  }
  EXPECT_EQ(nlohmann::json::parse(read_text(artifacts / "labels" / "metrics.json"))["passed"], false);
}

}  // namespace
}  // namespace radar4d::testing
