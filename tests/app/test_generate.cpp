// `radar4d generate` and `radar4d project` end to end: the dataset NumPy loads, shards merged
// and a killed run resumed give the bytes of one uninterrupted run, recorded PCDs in the three
// layouts give the heatmaps of the synthetic frames, and bad input leaves nothing behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "infer/heatmap/heatmaps.hpp"
#include "infer/io/calibration_file.hpp"
#include "infer/io/radar_pcd.hpp"
#include "infer/io/recorded_pcd.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

using ::testing::HasSubstr;

const fs::path kScenes = fs::path(RADAR4D_SOURCE_DIR) / "scenes";
const fs::path kChecker = fs::path(RADAR4D_SOURCE_DIR) / "tests/infer/dataset/check_dataset4d.py";
constexpr int kFrames = 6;

std::string scene_args() {
  return quote(kScenes / "yard_demo.yaml") + " " + quote(kScenes / "tent_dust_stand_clear.yaml") + " --frames " +
         std::to_string(kFrames);
}

// The reference: one uninterrupted run on two threads, made once for the suite.
class Generate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir();
    result_ = new CommandResult(run_radar4d("generate " + scene_args() + " --threads 2 --out " + quote(reference()), 300));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete tmp_;
  }
  static fs::path reference() { return tmp_->path() / "reference"; }
  static const CommandResult& result() { return *result_; }

  static TempDir* tmp_;
  static CommandResult* result_;
};
TempDir* Generate::tmp_ = nullptr;
CommandResult* Generate::result_ = nullptr;

TEST_F(Generate, NumPyLoadsEveryArrayAndTheIndicesMatchTheFiles) {
  ASSERT_EQ(result().exit_code, 0) << result().err;
  // The spec's statistics, printed beside the paper's.
  EXPECT_THAT(result().out, HasSubstr("frames                       12"));
  EXPECT_THAT(result().out, HasSubstr("person pixels of the masks"));
  EXPECT_THAT(result().out, HasSubstr("masks with a person"));
  EXPECT_THAT(result().out, HasSubstr("points per frame             p50"));

  const CommandResult check =
      run_command(std::string(RADAR4D_PYTHON) + " " + quote(kChecker) + " " + quote(reference() / "Dataset4d"));
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_THAT(check.out, HasSubstr("ok 12 frames"));

  const auto tree = read_tree(reference() / "Dataset4d");
  for (const char* file : {"data_seq_ref.json", "light_dataset_frame_oriented.json", "pcd_stats.json", "ea_stats_all.json",
                           "er_stats_all.json", "ed_stats_all.json", "ra_stats_all.json", "da_stats_all.json",
                           "ea_weights.json", "seq_tags.json", "dataset_stats.json"}) {
    EXPECT_TRUE(tree.count(file)) << file;
  }
  // Fixed from the preset, and said so.
  EXPECT_THAT(tree.at("pcd_stats.json"), HasSubstr("\"fixed_from\": \"sensor preset hugin-a3\""));
  EXPECT_THAT(tree.at("seq_tags.json"), HasSubstr("\"environment\": \"tent\""));
  // The person standing in the tent is in the masks.
  EXPECT_THAT(tree.at("dataset_stats.json"), ::testing::Not(HasSubstr("\"masks_with_person_fraction\": 0.0,")));
}

TEST_F(Generate, ConcurrentShardsOnOneThreadMergedEqualTheSingleRun) {
  ASSERT_EQ(result().exit_code, 0) << result().err;
  TempDir tmp;
  const fs::path out = tmp / "sharded";
  // Shards 2/3 and 1/3 at the same time into the same folder, as a job array would run them.
  const std::string shard = quote(RADAR4D_BINARY) + " generate " + scene_args() + " --threads 1 --out " + quote(out);
  const CommandResult both = run_command("timeout 300 " + shard + " --shard 2/3 & a=$!; timeout 300 " + shard +
                                         " --shard 1/3 & b=$!; wait $a; ra=$?; wait $b; rb=$?; echo \"$ra $rb\"");
  ASSERT_THAT(both.out, HasSubstr("0 0")) << both.err;
  // Merging before the last shard is done names the missing frame and writes no index.
  const CommandResult early = run_radar4d("generate --merge " + quote(out));
  EXPECT_EQ(early.exit_code, 2) << early.err;
  EXPECT_THAT(early.err, HasSubstr("is not finished"));
  EXPECT_FALSE(fs::exists(out / "Dataset4d" / "data_seq_ref.json"));

  const CommandResult last = run_radar4d("generate " + scene_args() + " --threads 1 --shard 3/3 --out " + quote(out), 300);
  ASSERT_EQ(last.exit_code, 0) << last.err;
  const CommandResult merge = run_radar4d("generate --merge " + quote(out));
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  EXPECT_EQ(merge.out, result().out) << "the merge prints the single run's statistics";

  expect_same_files(reference(), out, "");
}

TEST_F(Generate, AKilledRunResumedEqualsTheSingleRun) {
  ASSERT_EQ(result().exit_code, 0) << result().err;
  TempDir tmp;
  const fs::path out = tmp / "killed";
  // Start a run, SIGKILL it once two frames are finished, check it was cut short.
  const std::string records = (out / "Dataset4d" / ".radar4d" / "frames").string();
  const std::string script = quote(RADAR4D_BINARY) + " generate " + scene_args() + " --threads 2 --out " + quote(out) +
                             " >/dev/null 2>&1 & pid=$!; "
                             "for i in $(seq 1 3000); do n=$(find '" + records +
                             "' -name '*.json' 2>/dev/null | wc -l); [ \"$n\" -ge 2 ] && break; sleep 0.01; done; "
                             "kill -9 $pid; wait $pid; echo killed";
  const CommandResult killed = run_command(script);
  ASSERT_THAT(killed.out, HasSubstr("killed"));
  ASSERT_FALSE(fs::exists(out / "Dataset4d" / "data_seq_ref.json")) << "the run finished before it was killed";

  // --resume skips the finished frames, redoes the rest and leaves the bytes of one run.
  const CommandResult resumed = run_radar4d("generate " + scene_args() + " --threads 1 --resume --out " + quote(out), 300);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("already finished"));

  expect_same_files(reference(), out, "");
}

TEST_F(Generate, OtherScenesIntoTheSameFolderAreRefused) {
  ASSERT_EQ(result().exit_code, 0) << result().err;
  TempDir tmp;
  const fs::path out = tmp / "d";
  ASSERT_EQ(run_radar4d("generate " + quote(kScenes / "yard_demo.yaml") + " --frames 1 --out " + quote(out)).exit_code, 0);
  const CommandResult other = run_radar4d("generate " + quote(kScenes / "yard_demo.yaml") + " --frames 2 --out " + quote(out));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr("other scenes or options"));
}

// Shards of a Slurm array start together: one may find the folder another has just made, holding
// only that shard's temporaries (CI once caught a shard refusing it). That is accepted; a folder
// with anything else in it and no plan is still refused.
TEST(GenerateInput, AnotherShardsSetupInFlightIsAcceptedAndAForeignFolderRefused) {
  TempDir tmp;
  const std::string scene = quote(kScenes / "yard_demo.yaml") + " --frames 1 --threads 1";
  const fs::path in_flight = tmp / "in_flight";
  write_text(in_flight / "Dataset4d" / ".radar4d" / ".plan.json.4242.tmp", "{\"half\": ");
  write_text(in_flight / "Dataset4d" / ".radar4d" / ".write-probe.4243.tmp", "");
  const CommandResult accepted = run_radar4d("generate " + scene + " --shard 1/2 --out " + quote(in_flight));
  EXPECT_EQ(accepted.exit_code, 0) << accepted.err;
  EXPECT_TRUE(fs::is_regular_file(in_flight / "Dataset4d" / ".radar4d" / "plan.json"));

  const fs::path empty_bookkeeping = tmp / "empty_bookkeeping";
  fs::create_directories(empty_bookkeeping / "Dataset4d" / ".radar4d");
  const CommandResult also = run_radar4d("generate " + scene + " --out " + quote(empty_bookkeeping));
  EXPECT_EQ(also.exit_code, 0) << also.err;

  for (const fs::path& foreign : {fs::path("Dataset4d") / "notes.txt", fs::path("Dataset4d") / ".radar4d" / "plan.old"}) {
    const fs::path out = tmp / ("foreign_" + foreign.filename().string());
    write_text(out / foreign, "someone else's\n");
    const CommandResult refused = run_radar4d("generate " + scene + " --shard 1/2 --out " + quote(out));
    EXPECT_EQ(refused.exit_code, 2) << foreign;
    EXPECT_THAT(refused.err, HasSubstr("holds no radar4d dataset plan")) << foreign;
    EXPECT_FALSE(fs::exists(out / "Dataset4d" / ".radar4d" / "plan.json")) << foreign;
  }
}

// Recorded sequences in each of the three layouts, made from `simulate` output of the reference's
// first scene, projected with the reference's statistics, give its heatmaps byte for byte.
TEST_F(Generate, RecordedLayoutsGiveTheSyntheticHeatmaps) {
  ASSERT_EQ(result().exit_code, 0) << result().err;
  TempDir tmp;
  const fs::path simulated = tmp / "radar4d" / "yard_demo";
  const CommandResult sim =
      run_radar4d("simulate " + quote(kScenes / "yard_demo.yaml") + " --frames " + std::to_string(kFrames) + " --out " + quote(simulated));
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const infer::ThermalCalibration calibration = infer::read_calibration_file(simulated / "calibration.yaml");

  const fs::path sensrad = tmp / "sensrad" / "yard_demo";
  const fs::path projected = tmp / "projected" / "yard_demo";
  fs::create_directories(sensrad / "thermal");
  fs::create_directories(sensrad / "labels");
  fs::create_directories(projected / "thermal");
  fs::create_directories(projected / "labels");
  fs::copy_file(simulated / "calibration.yaml", sensrad / "calibration.yaml");
  for (int f = 0; f < kFrames; ++f) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d", f);
    const fs::path frame = simulated / "frames" / name;
    const std::vector<RadarPoint> points = infer::read_radar_pcd(frame / "radar.pcd");
    const std::string stem = std::string("scan_") + name;
    infer::write_sensrad_pcd(sensrad / (stem + ".pcd"), points);
    infer::write_projected_pcd(projected / (stem + ".pcd"),
                               infer::project_to_image(points, calibration.thermal_from_radar, calibration.intrinsics));
    for (const fs::path& folder : {sensrad, projected}) {
      fs::copy_file(frame / "thermal.png", folder / "thermal" / (stem + ".png"));
      fs::copy_file(frame / "labels.png", folder / "labels" / (stem + ".png"));
    }
  }

  const fs::path stats = reference() / "Dataset4d" / "pcd_stats.json";
  for (const char* layout : {"radar4d", "sensrad", "projected"}) {
    const fs::path out = tmp / (std::string("out_") + layout);
    const CommandResult r = run_radar4d("project " + quote(tmp / layout) + " --stats " + quote(stats) + " --out " + quote(out));
    ASSERT_EQ(r.exit_code, 0) << layout << ": " << r.err;
    expect_same_files(reference() / "Dataset4d" / "yard_demo", out / "Dataset4d" / "yard_demo", layout);
  }
}

// One line on stderr, exit 2, the file named, and no dataset folder.
void expect_refused(const CommandResult& r, const std::string& names, const fs::path& out) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto lines = split_lines(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_THAT(lines.back(), HasSubstr("radar4d: error: "));
  EXPECT_THAT(lines.back(), HasSubstr(names));
  EXPECT_FALSE(fs::exists(out / "Dataset4d")) << "bad input left a dataset behind: " << r.err;
}

TEST(Project, MalformedPcdFilesAreRefusedBeforeAnythingIsWritten) {
  TempDir tmp;
  const std::string header =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z power doppler\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 1 1\n";
  auto ascii = [&](int width, int points, const std::string& rows) {
    return header + "WIDTH " + std::to_string(width) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
           std::to_string(points) + "\nDATA ascii\n" + rows;
  };
  const std::string good = ascii(2, 2, "320 256 10 30 -1\n100 50 20 25 0.5\n");
  const std::map<std::string, std::string> bad = {
      {"truncated", ascii(3, 3, "320 256 10 30 -1\n100 50 20 25 0.5\n")},
      {"field_count", ascii(2, 2, "320 256 10 30\n100 50 20 25 0.5\n")},
      {"nan", ascii(2, 2, "320 256 nan 30 -1\n100 50 20 25 0.5\n")},
      {"lying_header", ascii(2, 3, "320 256 10 30 -1\n100 50 20 25 0.5\n")},
  };
  for (const auto& [name, text] : bad) {
    const fs::path sequence = tmp / name / "seq";
    fs::create_directories(sequence);
    write_text(sequence / "000000.pcd", good);
    write_text(sequence / "000001.pcd", text);
    const fs::path out = tmp / ("out_" + name);
    expect_refused(run_radar4d("project " + quote(tmp / name) + " --out " + quote(out)), "000001.pcd", out);
  }
  // The good one alone works.
  const fs::path sequence = tmp / "good" / "seq";
  fs::create_directories(sequence);
  write_text(sequence / "000000.pcd", good);
  write_text(sequence / "000001.pcd", good);
  const CommandResult ok = run_radar4d("project " + quote(tmp / "good") + " --out " + quote(tmp / "out_good"));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  // No thermal images and no labels in this recording: arrays and indices only.
  const CommandResult check = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kChecker) + " " +
                                          quote(tmp / "out_good" / "Dataset4d") + " --no-annotations --no-camera-images");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_THAT(check.out, HasSubstr("ok 2 frames"));
}

TEST(Project, RadarFramePointsWithoutCalibrationAndUnwritableOutputsAreRefused) {
  TempDir tmp;
  const fs::path sequence = tmp / "rec" / "seq";
  fs::create_directories(sequence);
  std::vector<RadarPoint> points(3);
  for (int i = 0; i < 3; ++i) {
    points[i].x_m = 5.0f + i;
    points[i].range_m = 5.0f + i;
    points[i].power_db = 20.0f + i;
    points[i].doppler_mps = -1.0f + i;
  }
  infer::write_sensrad_pcd(sequence / "a.pcd", points);
  const fs::path out = tmp / "out";
  expect_refused(run_radar4d("project " + quote(tmp / "rec") + " --out " + quote(out)), "calibration", out);
  expect_refused(run_radar4d("project " + quote(tmp / "rec") + " --calib " + quote(tmp / "nope.yaml") + " --out " + quote(out)),
                 "nope.yaml", out);

  // An output folder below a regular file cannot be made.
  write_text(tmp / "file", "x");
  infer::ThermalCalibration calibration;
  calibration.intrinsics = PinholeIntrinsics::from_hfov(640, 512, 0.785);
  calibration.thermal_from_radar.linear() = optical_from_body_axes();
  infer::write_calibration_file(tmp / "calib.yaml", calibration);
  const CommandResult r = run_radar4d("project " + quote(tmp / "rec") + " --calib " + quote(tmp / "calib.yaml") + " --out " +
                                      quote(tmp / "file" / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("cannot create output folder"));

  const CommandResult g = run_radar4d("generate " + quote(kScenes / "yard_demo.yaml") + " --frames 1 --out " +
                                      quote(tmp / "file" / "gen"));
  EXPECT_EQ(g.exit_code, 2) << g.err;
  EXPECT_THAT(g.err, HasSubstr("cannot create output folder"));
}

// A sweep file as a scene: one sequence per point, named <sweep>-NN, each equal to the scene
// it describes (here the base with another seed, which `--seed` also makes), its own frames kept
// under --frames, and all points in one split group; a `group` tag joins a scene to another's.
TEST(GenerateSweeps, EachPointIsTheSequenceOfItsSceneAndGroupsShareASplit) {
  TempDir tmp;
  // A twin that names the scene it copies as its group, as the library's clear twins do (meshes
  // resolve from the assets folder, so the copy may live anywhere).
  const std::string twin = read_bytes(kScenes / "tent_dust_stand_clear.yaml");
  ASSERT_THAT(twin, HasSubstr("group: tent_dust_stand}"));
  write_text(tmp / "tent_dust_stand_twin.yaml", twin);
  write_text(tmp / "yard_seeds.yaml", "version: 1\nbase: " + (kScenes / "yard_demo.yaml").string() +
                                          "\nframes: 2\nvary:\n  - key: seed\n    values: [5, 6]\n");
  const CommandResult swept =
      run_radar4d("generate " + quote(tmp / "yard_seeds.yaml") + " " + quote(kScenes / "tent_dust_stand.yaml") + " " +
                      quote(tmp / "tent_dust_stand_twin.yaml") + " --frames 1 --threads 2 --out " + quote(tmp / "swept"),
                  300);
  ASSERT_EQ(swept.exit_code, 0) << swept.err;
  const CommandResult seeded = run_radar4d(
      "generate " + quote(kScenes / "yard_demo.yaml") + " --seed 6 --frames 2 --threads 2 --out " + quote(tmp / "seeded"), 300);
  ASSERT_EQ(seeded.exit_code, 0) << seeded.err;

  const fs::path root = tmp / "swept" / "Dataset4d";
  const auto point = read_tree(root / "yard_seeds-02");
  const auto expected = read_tree(tmp / "seeded" / "Dataset4d" / "yard_demo");
  ASSERT_EQ(point.size(), expected.size());
  for (const auto& [name, bytes] : expected) {
    if (name.find(".npy") == std::string::npos) continue;  // the arrays; the records name their sequence
    ASSERT_TRUE(point.count(name)) << name;
    EXPECT_TRUE(point.at(name) == bytes) << name << " differs from the scene with seed 6";
  }
  EXPECT_TRUE(read_tree(root / "yard_seeds-01") != point) << "the two points made the same frames";
  EXPECT_TRUE(fs::exists(root / "tent_dust_stand" / "elevation_azimuth_processed"));

  const auto splits = nlohmann::json::parse(read_bytes(root / "data_seq_ref.json"));
  EXPECT_EQ(splits.at("yard_seeds-01").at("split"), splits.at("yard_seeds-02").at("split"));
  EXPECT_EQ(splits.at("tent_dust_stand").at("split"), splits.at("tent_dust_stand_twin").at("split"));
  const auto tags = nlohmann::json::parse(read_bytes(root / "seq_tags.json"));
  EXPECT_EQ(tags.at("yard_seeds-01").at("group"), "yard_seeds");
  EXPECT_EQ(tags.at("tent_dust_stand_twin").at("group"), "tent_dust_stand");
  // 2 + 2 frames of the sweep (its own frames: 2 wins over --frames 1), 1 + 1 of the tents.
  EXPECT_THAT(swept.out, HasSubstr("frames                       6"));
}

// `--stratify action`: every action's groups spread over the splits, the choice recorded in the
// plan (so --merge and --resume deal the same way) and in dataset_stats.json. A sweep of twelve
// one-frame sequences in twelve groups, six standing and six lying; dealt plainly with split
// seed 0, the lying ones get no Validation sequence (5 / 0 / 1).
TEST(GenerateSweeps, StratifiedSplitSpreadsEveryActionAndIsRecorded) {
  TempDir tmp;
  std::string values;
  for (int i = 0; i < 12; ++i) {
    values += std::string(i ? ", " : "") + "{environment: yard, action: " + (i % 2 ? "lie" : "stand") + ", group: g" +
              std::to_string(i) + "}";
  }
  write_text(tmp / "yard_actions.yaml", "version: 1\nbase: " + (kScenes / "yard_demo.yaml").string() +
                                            "\nframes: 1\nvary:\n  - key: tags\n    values: [" + values + "]\n");
  const CommandResult made = run_radar4d(
      "generate " + quote(tmp / "yard_actions.yaml") + " --stratify action --threads 2 --out " + quote(tmp / "data"), 300);
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const fs::path root = tmp / "data" / "Dataset4d";
  const auto splits = nlohmann::json::parse(read_bytes(root / "data_seq_ref.json"));
  const auto tags = nlohmann::json::parse(read_bytes(root / "seq_tags.json"));
  std::map<std::string, std::map<std::string, int>> by_action;
  for (const auto& [name, entry] : splits.items()) ++by_action[tags.at(name).at("action")][entry.at("split")];
  ASSERT_EQ(by_action.size(), 2u);
  // Six groups per action at 0.563 / 0.165 / 0.272 (3.4 / 1.0 / 1.6): every split gets one, and
  // Train is within one group of its share.
  for (const auto& [action, counts] : by_action) {
    for (const char* split : {"Train", "Validation", "Test"}) EXPECT_TRUE(counts.count(split)) << action << " has no " << split;
    EXPECT_NEAR(counts.count("Train") ? counts.at("Train") : 0, 3.4, 1.0) << action;
  }
  const auto plan = nlohmann::json::parse(read_bytes(root / ".radar4d" / "plan.json"));
  EXPECT_EQ(plan.at("split_stratify"), nlohmann::json::array({"action"}));
  const auto stats = nlohmann::json::parse(read_bytes(root / "dataset_stats.json"));
  EXPECT_EQ(stats.at("made_by").at("split_stratify"), nlohmann::json::array({"action"}));
  // Resuming with another stratification is another dataset: refused, nothing changed.
  const CommandResult other = run_radar4d(
      "generate " + quote(tmp / "yard_actions.yaml") + " --stratify environment --resume --threads 2 --out " + quote(tmp / "data"), 300);
  EXPECT_EQ(other.exit_code, 2) << other.err;
  EXPECT_EQ(nlohmann::json::parse(read_bytes(root / "data_seq_ref.json")), splits);
}

TEST(GenerateInput, BadScenesAndShardsAreRefusedWithNothingWritten) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  write_text(tmp / "broken.yaml", "version: 1\nframes: 2\nno_such_key: 3\n");
  expect_refused(run_radar4d("generate " + quote(kScenes / "yard_demo.yaml") + " " + quote(tmp / "broken.yaml") +
                             " --out " + quote(out)),
                 "broken.yaml:", out);
  expect_refused(run_radar4d("generate " + quote(kScenes / "yard_demo.yaml") + " --shard 4/3 --out " + quote(out)), "--shard",
                 out);
  expect_refused(run_radar4d("generate " + quote(kScenes / "yard_demo.yaml") + " " + quote(kScenes / "yard_demo.yaml") +
                             " --out " + quote(out)),
                 "yard_demo", out);
}

}  // namespace
}  // namespace radar4d::testing
