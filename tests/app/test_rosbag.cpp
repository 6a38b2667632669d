// ROS 1 interop end to end (issue 10): a run recorded with `simulate --rosbag` is what ROS's own
// Python rosbag reads (counts, types, stamps, cloud fields and values equal to the run's PCDs);
// `extract` gives the run's files back byte for byte, and `project` of the extraction or of the
// bag itself gives the heatmaps `generate` makes of the scene; compressed bags read the same;
// the same run gives the same bag bytes; bad options and generate given a bag are refused.
// Malformed bags are cases of tests/bad-inputs (cases.json, "bag/...").
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

using ::testing::HasSubstr;

const fs::path kScene = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "yard_demo.yaml";
const fs::path kChecker = fs::path(RADAR4D_SOURCE_DIR) / "tests" / "app" / "check_rosbag.py";
constexpr int kFrames = 4;
// Not a whole second, so the nanoseconds of the stamps are exercised.
constexpr const char* kStart = "1700000000.25";
constexpr const char* kStartNs = "1700000000.250000000";

std::string frame_name(int frame) {
  char name[16];
  std::snprintf(name, sizeof name, "%06d", frame);
  return name;
}

// The frame files of a stamp: start + frame × 0.1 s (yard_demo runs at 10 Hz).
std::string stem_of(int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "1700000000.%09d", 250000000 + frame * 100000000);
  return name;
}

// One simulated run with its bag, and generate's dataset of the same scene, made once.
class Rosbag : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir();
    simulate_ = new CommandResult(run_radar4d("simulate " + quote(kScene) + " --frames " + std::to_string(kFrames) +
                                              " --threads 2 --out " + quote(simulated()) + " --rosbag " + quote(bag()) +
                                              " --rosbag-start-time " + kStart));
    generate_ = new CommandResult(run_radar4d("generate " + quote(kScene) + " --frames " + std::to_string(kFrames) +
                                              " --threads 2 --out " + quote(generated())));
  }
  static void TearDownTestSuite() {
    delete simulate_;
    delete generate_;
    delete tmp_;
  }
  static fs::path root() { return tmp_->path(); }
  static fs::path simulated() { return root() / "sim"; }
  static fs::path bag() { return root() / "yard_demo.bag"; }
  static fs::path generated() { return root() / "generated"; }
  void SetUp() override {
    ASSERT_EQ(simulate_->exit_code, 0) << simulate_->err;
    ASSERT_EQ(generate_->exit_code, 0) << generate_->err;
  }

  static TempDir* tmp_;
  static CommandResult* simulate_;
  static CommandResult* generate_;
};
TempDir* Rosbag::tmp_ = nullptr;
CommandResult* Rosbag::simulate_ = nullptr;
CommandResult* Rosbag::generate_ = nullptr;

TEST_F(Rosbag, PythonRosbagReadsTheRunAsThePcdFilesHoldIt) {
  EXPECT_THAT(simulate_->err, HasSubstr("recorded the run as ROS 1 bag"));
  EXPECT_FALSE(fs::exists(root() / ".yard_demo.bag.tmp")) << "the temporary bag was left behind";
  const CommandResult check = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kChecker) + " " + quote(bag()) + " " +
                                          quote(simulated()) + " --frames " + std::to_string(kFrames) + " --start " +
                                          kStartNs);
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_THAT(check.out, HasSubstr("ok 4 frames"));
}

TEST_F(Rosbag, ExtractGivesTheRunsFilesBackNamedByStamp) {
  const fs::path out = root() / "extracted";
  const CommandResult r = run_radar4d("extract " + quote(bag()) + " --out " + quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("yard_demo: 4 frames, 4 with a thermal image, calibration.yaml from camera_info"));
  const fs::path sequence = out / "yard_demo";
  for (int f = 0; f < kFrames; ++f) {
    const fs::path frame = simulated() / "frames" / frame_name(f);
    const std::string stem = stem_of(f);
    EXPECT_EQ(read_bytes(sequence / (stem + ".pcd")), read_bytes(frame / "radar.pcd")) << stem;
    EXPECT_EQ(read_bytes(sequence / "thermal" / (stem + ".png")), read_bytes(frame / "thermal.png")) << stem;
    EXPECT_EQ(read_bytes(sequence / "labels" / (stem + ".png")), read_bytes(frame / "labels.png")) << stem;
    EXPECT_EQ(read_bytes(sequence / "camera" / (stem + ".png")), read_bytes(frame / "camera.png")) << stem;
  }
  // camera_info and /tf_static give back the calibration simulate wrote.
  EXPECT_EQ(read_bytes(sequence / "calibration.yaml"), read_bytes(simulated() / "calibration.yaml"));
  EXPECT_THAT(read_bytes(sequence / "extraction.json"), HasSubstr("\"thermal_offset_ms\": 0.0"));

  // A second extraction into the same folder is refused rather than mixed in.
  const CommandResult again = run_radar4d("extract " + quote(bag()) + " --out " + quote(out));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("already exists and is not empty"));
}

// The round trip of the issue: the bag's extraction projected, and the bag projected directly,
// with generate's point statistics, give generate's sequence byte for byte (heatmaps, masks and
// thermal images).
TEST_F(Rosbag, ProjectOfTheExtractionOrOfTheBagGivesGeneratesHeatmaps) {
  const fs::path extracted = root() / "roundtrip" / "extracted";
  ASSERT_EQ(run_radar4d("extract " + quote(bag()) + " --out " + quote(extracted)).exit_code, 0);
  const fs::path stats = generated() / "Dataset4d" / "pcd_stats.json";
  const fs::path from_extraction = root() / "roundtrip" / "from_extraction";
  const CommandResult a = run_radar4d("project " + quote(extracted) + " --stats " + quote(stats) + " --out " + quote(from_extraction));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  expect_same_files(generated() / "Dataset4d" / "yard_demo", from_extraction / "Dataset4d" / "yard_demo", "extract, project");

  const fs::path from_bag = root() / "roundtrip" / "from_bag";
  const CommandResult b = run_radar4d("project " + quote(bag()) + " --stats " + quote(stats) + " --out " + quote(from_bag));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  expect_same_files(generated() / "Dataset4d" / "yard_demo", from_bag / "Dataset4d" / "yard_demo", "project BAG");
  EXPECT_THAT(read_bytes(from_bag / "Dataset4d" / "dataset_stats.json"), HasSubstr(bag().string()));
  EXPECT_EQ(list_tree(from_bag).size(), list_tree(from_extraction).size()) << "the scratch extraction was left behind";
}

TEST_F(Rosbag, CompressedBagsReadTheSameAndARunGivesTheSameBagBytes) {
  const fs::path out = root() / "compressed";
  for (const char* compression : {"lz4", "bz2"}) {
    const fs::path file = out / (std::string(compression) + ".bag");
    const CommandResult r = run_radar4d("simulate " + quote(kScene) + " --frames 1 --threads 1 --out " + quote(out / compression) +
                                        " --rosbag " + quote(file) + " --rosbag-compression " + compression);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const CommandResult check = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kChecker) + " " + quote(file) + " " +
                                            quote(out / compression) + " --frames 1 --start 1700000000.000000000");
    EXPECT_EQ(check.exit_code, 0) << compression << ": " << check.out << check.err;
    const CommandResult e = run_radar4d("extract " + quote(file) + " --out " + quote(out / (std::string("x_") + compression)));
    ASSERT_EQ(e.exit_code, 0) << e.err;
    EXPECT_EQ(read_bytes(out / (std::string("x_") + compression) / compression / "1700000000.000000000.pcd"),
              read_bytes(out / compression / "frames" / "000000" / "radar.pcd"));
  }
  // Deterministic output: the same run on two threads records the same bytes as on one.
  const CommandResult twice = run_radar4d("simulate " + quote(kScene) + " --frames 1 --threads 2 --out " + quote(out / "again") +
                                          " --rosbag " + quote(out / "again.bag") + " --rosbag-compression lz4");
  ASSERT_EQ(twice.exit_code, 0) << twice.err;
  EXPECT_TRUE(read_bytes(out / "again.bag") == read_bytes(out / "lz4.bag")) << "the bag bytes differ between runs";
}

TEST(RosbagOptions, BadOptionsAreRefusedBeforeAnythingIsWritten) {
  TempDir tmp;
  struct Case {
    std::string options;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"--rosbag-start-time 17e8", "--rosbag-start-time: expected seconds since the epoch"},
      {"--rosbag-start-time 0", "is outside what a ROS 1 bag holds"},
      {"--rosbag-start-time 99999999999", "expected seconds since the epoch"},
      {"--rosbag-compression zip", "--rosbag-compression: expected none, lz4 or bz2"},
      {"--radar-topic 'radar points'", "--radar-topic: 'radar points' is not a ROS topic name"},
      {"--thermal-topic /cams/thermal --camera-topic /cams/color", "two streams would share the topic /cams/camera_info"},
  };
  for (const Case& c : cases) {
    const fs::path out = tmp / "out";
    const CommandResult r = run_radar4d("simulate " + quote(kScene) + " --frames 1 --out " + quote(out) + " --rosbag " +
                                        quote(tmp / "run.bag") + " " + c.options);
    EXPECT_EQ(r.exit_code, 2) << c.options << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.options;
    EXPECT_FALSE(fs::exists(out)) << c.options;
    EXPECT_FALSE(fs::exists(tmp / "run.bag")) << c.options;
  }
  const CommandResult no_bag = run_radar4d("simulate " + quote(kScene) + " --frames 1 --out " + quote(tmp / "out") +
                                           " --rosbag-start-time 5");
  EXPECT_EQ(no_bag.exit_code, 2);
  EXPECT_THAT(no_bag.err, HasSubstr("--rosbag-start-time needs --rosbag FILE"));
}

}  // namespace
}  // namespace radar4d::testing
