// `radar4d run` and `radar4d stress` end to end with a small checkpoint trained here: the output
// layout, predictions only for frames with T − 1 predecessors, metrics.json against an
// independent NumPy scoring of the written masks, the masks equal to `radar4d infer` on the same
// frames, a rerun that replaces the frames, a two-point sweep's report, and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <cstring>
#include <regex>

#include "infer/io/png_codec.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

using ::testing::HasSubstr;

const fs::path kScene = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "tent_dust_stand_clear.yaml";
const fs::path kRunMetricsChecker = fs::path(RADAR4D_SOURCE_DIR) / "tests/app/check_run_metrics.py";

nlohmann::json read_json(const fs::path& file) { return nlohmann::json::parse(read_text(file)); }

// A five-frame Dataset4d of kScene and a TMVA4D-CNN-3 (T = 3) trained on it for a few steps:
// with the weighted cross-entropy it marks some pixels person, right and wrong (seed 3: person
// Dice 0.13), so the scoring below compares something. Written into `root`.
CommandResult make_dataset_and_checkpoint(const fs::path& root) {
  CommandResult result = run_radar4d("generate " + quote(kScene) + " --frames 5 --split-ratios 1,0,0 --threads 2 --out " +
                                         quote(root / "dataset"),
                                     300);
  if (result.exit_code != 0) return result;
  return run_radar4d("train " + quote(root / "dataset") +
                         " --model tmva4d-cnn-3 --width 0.0625 --batch 3 --lr 1e-2 --loss wce --max-steps 3 --seed 3 --threads 2 "
                         "--out " + quote(root / "train"),
                     300);
}

// ctest runs each test case in a process of its own; the dataset and checkpoint are made once per
// ctest run by SharedFixture.MakesTheDatasetAndCheckpoint, a CTest fixture of the other cases
// (tests/app/CMakeLists.txt), into RADAR4D_SHARED_FIXTURE_DIR. Run outside ctest (no such folder),
// the suite makes its own.
const char* shared_fixture_dir() { return std::getenv("RADAR4D_SHARED_FIXTURE_DIR"); }

TEST(SharedFixture, MakesTheDatasetAndCheckpoint) {
  if (shared_fixture_dir() == nullptr) GTEST_SKIP() << "RADAR4D_SHARED_FIXTURE_DIR is not set (ctest sets it)";
  const fs::path root = shared_fixture_dir();
  fs::remove_all(root);
  const CommandResult made = make_dataset_and_checkpoint(root);
  ASSERT_EQ(made.exit_code, 0) << made.err;
}

class RunCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (shared_fixture_dir() != nullptr && fs::is_regular_file(fs::path(shared_fixture_dir()) / "train" / "last.ckpt")) {
      root_ = new fs::path(shared_fixture_dir());
      setup_ = new CommandResult{0, "", ""};
      return;
    }
    tmp_ = new TempDir();
    root_ = new fs::path(tmp_->path());
    setup_ = new CommandResult(make_dataset_and_checkpoint(*root_));
  }
  static void TearDownTestSuite() {
    delete setup_;
    delete root_;
    delete tmp_;
  }
  void SetUp() override { ASSERT_EQ(setup_->exit_code, 0) << setup_->err; }
  static fs::path dataset() { return *root_ / "dataset"; }
  static fs::path checkpoint() { return *root_ / "train" / "last.ckpt"; }
  static std::string run_args(const fs::path& out, int frames) {
    return "run " + quote(kScene) + " --frames " + std::to_string(frames) + " --checkpoint " + quote(checkpoint()) +
           " --threads 2 --out " + quote(out);
  }

  static TempDir* tmp_;        // only when the suite makes its own dataset and checkpoint
  static fs::path* root_;
  static CommandResult* setup_;
};
TempDir* RunCommand::tmp_ = nullptr;
fs::path* RunCommand::root_ = nullptr;
CommandResult* RunCommand::setup_ = nullptr;

TEST_F(RunCommand, WritesFramesPredictionsMetricsAndStripAndScoresAsNumPyDoes) {
  TempDir tmp;
  const fs::path out = tmp / "run";
  const CommandResult run = run_radar4d(run_args(out, 5), 300);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("person dice "));
  for (const char* file : {"scene.yaml", "strip.png", "metrics.json"}) EXPECT_TRUE(fs::is_regular_file(out / file)) << file;
  EXPECT_EQ(read_bytes(out / "strip.png").substr(1, 3), "PNG");
  EXPECT_FALSE(fs::exists(out / ".radar4d-projected"));
  EXPECT_FALSE(fs::exists(out / ".radar4d-predictions"));

  // T = 3: frames 0 and 1 have no prediction, frames 2-4 do.
  for (int frame = 0; frame < 5; ++frame) {
    const fs::path folder = out / "frames" / ("00000" + std::to_string(frame));
    EXPECT_TRUE(fs::is_regular_file(folder / "radar.pcd")) << folder;
    EXPECT_EQ(fs::exists(folder / "mask_pred.png"), frame >= 2) << folder;
    EXPECT_EQ(fs::exists(folder / "probs.npy"), frame >= 2) << folder;
    if (frame >= 2) {
      EXPECT_EQ(fs::file_size(folder / "probs.npy"), 128u + 2u * 128u * 128u * 4u) << folder;
    }
  }

  const nlohmann::json metrics = read_json(out / "metrics.json");
  EXPECT_EQ(metrics.at("frames"), 3);
  EXPECT_EQ(metrics.at("first_predicted_frame"), 2);
  EXPECT_EQ(metrics.at("variant"), "tmva4d-cnn-3");
  for (const char* key : {"dice", "iou", "precision", "recall"}) {
    const double value = metrics.at("person").at(key).get<double>();
    EXPECT_GE(value, 0.0) << key;
    EXPECT_LE(value, 1.0) << key;
  }
  // The masks written are the checkpoint's decision: train recorded a person threshold in it.
  const CommandResult shown = run_radar4d("models show " + quote(checkpoint()));
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  const nlohmann::json meta = nlohmann::json::parse(shown.out.substr(shown.out.find('{')));
  ASSERT_TRUE(meta.contains("decision")) << meta.dump();
  const double threshold = meta.at("decision").at("person_threshold").get<double>();
  ASSERT_TRUE(metrics.contains("decision")) << metrics.dump();
  EXPECT_EQ(metrics.at("decision").at("person_threshold").get<double>(), threshold);
  // The generated dataset of the same scene, frames and seed has the same ground truth.
  char threshold_text[32];
  std::snprintf(threshold_text, sizeof threshold_text, "%.17g", threshold);
  const CommandResult numpy = run_command(quote(RADAR4D_PYTHON) + " " + quote(kRunMetricsChecker) + " " + quote(out) +
                                          " " + quote(dataset() / "Dataset4d") + " tent_dust_stand_clear " + threshold_text);
  ASSERT_EQ(numpy.exit_code, 0) << numpy.err;
  const nlohmann::json expected = nlohmann::json::parse(numpy.out);
  std::printf("[ run ] person metrics %s, NumPy's %s\n", metrics.at("person").dump().c_str(),
              expected.at("person").dump().c_str());
  EXPECT_EQ(expected.at("frames"), 3);
  EXPECT_GT(expected.at("person").at("precision").get<double>(), 0.0) << "the model predicts no person pixel right";
  EXPECT_GT(expected.at("person").at("recall").get<double>(), 0.0);
  EXPECT_LT(expected.at("person").at("precision").get<double>(), 1.0) << "nor any wrong";
  for (const char* key : {"dice", "iou", "precision", "recall"}) {
    EXPECT_NEAR(metrics.at("person").at(key).get<double>(), expected.at("person").at(key).get<double>(), 1e-12) << key;
    EXPECT_NEAR(metrics.at("decision").at("person").at(key).get<double>(), expected.at("masks").at(key).get<double>(), 1e-12)
        << key;
  }
  // The resolution oracle on the same annotations, as its NumPy peer computes it.
  const nlohmann::json& oracle = metrics.at("resolution_oracle");
  const nlohmann::json& expected_oracle = expected.at("resolution_oracle");
  EXPECT_EQ(oracle.at("threshold").get<double>(), expected_oracle.at("threshold").get<double>());
  EXPECT_NEAR(oracle.at("person").at("dice").get<double>(), expected_oracle.at("dice").get<double>(), 1e-12);
  EXPECT_NEAR(oracle.at("person").at("iou").get<double>(), expected_oracle.at("iou").get<double>(), 1e-12);
  EXPECT_GT(oracle.at("person").at("dice").get<double>(), 0.5) << "a person standing in the open";
  // The person's radar points, as NumPy counts them in the frames' PCD files.
  EXPECT_EQ(metrics.at("person_points_per_frame"), expected.at("person_points_per_frame"));
  EXPECT_GT(expected.at("person_points_per_frame").at("min").get<int>(), 0);

  // `radar4d infer` on the run's frames predicts the same masks.
  const fs::path inferred = tmp / "inferred";
  const CommandResult infer = run_radar4d("infer " + quote(out) + " --checkpoint " + quote(checkpoint()) +
                                          " --threads 2 --out " + quote(inferred), 300);
  ASSERT_EQ(infer.exit_code, 0) << infer.err;
  for (int frame = 2; frame < 5; ++frame) {
    const std::string name = "00000" + std::to_string(frame);
    EXPECT_EQ(read_bytes(inferred / "run" / (name + ".mask.png")), read_bytes(out / "frames" / name / "mask_pred.png"))
        << name;
  }
}

TEST_F(RunCommand, ARerunReplacesTheFramesOfTheEarlierRun) {
  TempDir tmp;
  const fs::path out = tmp / "run";
  ASSERT_EQ(run_radar4d(run_args(out, 5), 300).exit_code, 0);
  const CommandResult again = run_radar4d(run_args(out, 4), 300);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_FALSE(fs::exists(out / "frames" / "000004"));
  EXPECT_EQ(read_json(out / "metrics.json").at("frames"), 2);
}

TEST_F(RunCommand, BadInputIsExitCode2AndWritesNothing) {
  TempDir tmp;
  auto expect_bad = [](const CommandResult& r, const std::string& named) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("radar4d: error: "));
    EXPECT_THAT(r.err, HasSubstr(named));
  };
  // Fewer frames than the network takes.
  expect_bad(run_radar4d(run_args(tmp / "short", 2)), "--frames 2");
  EXPECT_FALSE(fs::exists(tmp / "short"));
  // A folder that holds something else.
  fs::create_directories(tmp / "occupied");
  write_text(tmp / "occupied" / "notes.txt", "mine\n");
  expect_bad(run_radar4d(run_args(tmp / "occupied", 5)), "not empty");
  EXPECT_EQ(list_tree(tmp / "occupied").size(), 1u);
  // A missing checkpoint and a missing scene.
  expect_bad(run_radar4d("run " + quote(kScene) + " --checkpoint " + quote(tmp / "none.ckpt") + " --out " + quote(tmp / "a")),
             "none.ckpt");
  expect_bad(run_radar4d("run " + quote(tmp / "none.yaml") + " --checkpoint " + quote(checkpoint()) + " --out " +
                         quote(tmp / "b")),
             "none.yaml");
  EXPECT_FALSE(fs::exists(tmp / "a"));
  EXPECT_FALSE(fs::exists(tmp / "b"));
}

// --live: the same predictions as the file-based run, frame by frame in memory (masks equal to
// run's mask_pred.png, the metrics equal), live.json with every stage's latency, a pace that
// holds (6 frames at 4 Hz cannot finish in under 1.25 s), a viewer that shows or skips each
// frame, and a stress sweep run live.
TEST_F(RunCommand, LiveRunPredictsWhatRunPredictsAndReportsEachStage) {
  TempDir tmp;
  const fs::path reference = tmp / "run";
  ASSERT_EQ(run_radar4d(run_args(reference, 6), 300).exit_code, 0);
  const fs::path out = tmp / "live";
  const CommandResult live = run_radar4d(run_args(out, 6) + " --live --live-rate 4", 300);
  ASSERT_EQ(live.exit_code, 0) << live.err;
  std::printf("%s", live.out.c_str());
  EXPECT_THAT(live.out, HasSubstr("Hz achieved (paced at 4 Hz)"));
  EXPECT_THAT(live.out, HasSubstr("person dice "));
  for (const char* stage : {"simulation", "projection", "inference", "perception", "images", "rendering", "display"}) {
    EXPECT_THAT(live.out, HasSubstr(stage));
  }
  EXPECT_EQ(read_bytes(out / "strip.png").substr(1, 3), "PNG");
  EXPECT_FALSE(fs::exists(out / "frames")) << "a live run writes no frame folders";

  // The viewer's strip of the last frame is `render`'s figure1 of the file-based run's frame 5 in
  // its camera, radar and prediction panels (the viewer draws perception's points, posing its own
  // world for the images). The thermal panel is left out: the run's is read back from
  // thermal.png, whose counts are 0.01 K, the viewer's from the temperatures themselves.
  ASSERT_EQ(run_radar4d("render " + quote(reference) + " --frames 5 --out " + quote(tmp / "frame5.png")).exit_code, 0);
  const Rgb8Image shown = infer::read_rgb8_png_pixels(out / "strip.png", "live strip");
  const Rgb8Image rendered = infer::read_rgb8_png_pixels(tmp / "frame5.png", "rendered strip");
  ASSERT_EQ(shown.width_px, rendered.width_px);
  ASSERT_EQ(shown.height_px, rendered.height_px);
  const int panel_px = shown.width_px / 4;  // camera | thermal | radar | prediction
  int differing = 0;
  for (int y = 0; y < shown.height_px; ++y)
    for (int x = 0; x < shown.width_px; ++x) {
      if (x >= panel_px && x < 2 * panel_px) continue;
      const std::size_t at = 3 * (static_cast<std::size_t>(y) * shown.width_px + x);
      differing += std::memcmp(&shown.rgb[at], &rendered.rgb[at], 3) != 0;
    }
  EXPECT_EQ(differing, 0) << "pixels of the camera, radar and prediction panels";

  // T = 3: frames 2-5 predicted, each mask the pixels of the file-based run's.
  for (int frame = 0; frame < 6; ++frame) {
    const std::string name = "00000" + std::to_string(frame);
    ASSERT_EQ(fs::exists(out / "masks" / (name + ".png")), frame >= 2) << name;
    if (frame < 2) continue;
    EXPECT_EQ(infer::read_gray8_png(out / "masks" / (name + ".png"), "mask").samples,
              infer::read_gray8_png(reference / "frames" / name / "mask_pred.png", "mask").samples)
        << name;
  }
  const nlohmann::json metrics = read_json(out / "metrics.json");
  const nlohmann::json expected = read_json(reference / "metrics.json");
  EXPECT_EQ(metrics.at("frames"), 4);
  EXPECT_EQ(metrics.at("person"), expected.at("person"));
  EXPECT_EQ(metrics.at("background"), expected.at("background"));
  ASSERT_TRUE(expected.contains("decision"));
  EXPECT_EQ(metrics.at("decision"), expected.at("decision"));
  EXPECT_EQ(metrics.at("resolution_oracle"), expected.at("resolution_oracle"));
  EXPECT_EQ(metrics.at("person_points_per_frame"), expected.at("person_points_per_frame"));

  const nlohmann::json report = read_json(out / "live.json");
  EXPECT_EQ(report.at("frames"), 6);
  EXPECT_EQ(report.at("target_hz"), 4.0);
  // Paced at 4 Hz, frame 5 starts 1.25 s after frame 0: the rate cannot exceed 4 Hz by much
  // (the first frame may finish late, which shortens the span a little).
  EXPECT_GT(report.at("achieved_hz").get<double>(), 0.0);
  EXPECT_LT(report.at("achieved_hz").get<double>(), 4.0 * 1.25);
  EXPECT_GE(report.at("wall_s").get<double>(), 1.25);
  // The viewer shows the last frame at least, and never more frames than there are.
  EXPECT_GE(report.at("shown_frames").get<int>(), 1);
  EXPECT_LE(report.at("shown_frames").get<int>(), 6);
  EXPECT_EQ(report.at("shown_frames").get<int>() + report.at("skipped_by_viewer").get<int>(), 6);
  for (const char* stage : {"simulation", "projection", "inference", "perception", "images", "rendering", "display"}) {
    const nlohmann::json& s = report.at("stages_ms").at(stage);
    EXPECT_GT(s.at("p50_ms").get<double>(), 0.0) << stage;
    EXPECT_LE(s.at("p50_ms").get<double>(), s.at("p95_ms").get<double>()) << stage;
    EXPECT_LE(s.at("p95_ms").get<double>(), s.at("max_ms").get<double>()) << stage;
  }

  // Unpaced, and --live-rate without --live is refused.
  EXPECT_EQ(run_radar4d(run_args(tmp / "unpaced", 4) + " --live --live-rate 0", 300).exit_code, 0);
  EXPECT_THAT(read_text(tmp / "unpaced" / "live.json"), HasSubstr("\"target_hz\": 0.0"));
  const CommandResult refused = run_radar4d(run_args(tmp / "refused", 4) + " --live-rate 3");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("--live-rate"));
  EXPECT_FALSE(fs::exists(tmp / "refused"));

  // A sweep run live adds each point's achieved rate and p95 latency.
  const fs::path sweep = tmp / "two_points.yaml";
  write_text(sweep, "version: 1\nbase: " + kScene.string() +
                        "\nframes: 3\nvary:\n  - key: people[0].position_m[0]\n    values: [6, 12]\n    label: distance_m\n");
  const CommandResult stress = run_radar4d("stress " + quote(sweep) + " --live --checkpoint " + quote(checkpoint()) +
                                               " --threads 2 --out " + quote(tmp / "stress"),
                                           300);
  ASSERT_EQ(stress.exit_code, 0) << stress.err;
  EXPECT_THAT(read_text(tmp / "stress" / "report.md"), HasSubstr("achieved Hz | p95 latency ms"));
  EXPECT_GT(read_json(tmp / "stress" / "report.json").at("points")[1].at("live").at("achieved_hz").get<double>(), 0.0);
}

// A two-point distance sweep: the report's table has two rows of fractions, equal to the points'
// own metrics.json, beside the HTML report, the plot and the worst-case strips.
TEST_F(RunCommand, ATwoPointSweepWritesAReportWithTwoRows) {
  TempDir tmp;
  const fs::path sweep = tmp / "two_points.yaml";
  write_text(sweep, "version: 1\nbase: " + kScene.string() +
                        "\nframes: 3\nvary:\n  - key: people[0].position_m[0]\n    values: [6, 12]\n    label: distance_m\n");
  const fs::path out = tmp / "stress";
  const CommandResult stress =
      run_radar4d("stress " + quote(sweep) + " --checkpoint " + quote(checkpoint()) + " --threads 2 --out " + quote(out), 300);
  ASSERT_EQ(stress.exit_code, 0) << stress.err;
  for (const char* file : {"report.md", "report.html", "report.json", "distance_m.png", "worst-1.png", "worst-2.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out / file)) << file;
  }
  const std::string markdown = read_text(out / "report.md");
  // frames, then dice, iou, precision, recall (of the masks written), argmax dice
  const std::regex row(R"(\| (6|12) \| 1 \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \|)");
  int rows = 0;
  for (std::sregex_iterator it(markdown.begin(), markdown.end(), row), end; it != end; ++it, ++rows) {
    for (int g = 2; g <= 6; ++g) {
      const double value = std::stod((*it)[g].str());
      EXPECT_GE(value, 0.0) << (*it)[0];
      EXPECT_LE(value, 1.0) << (*it)[0];
    }
  }
  EXPECT_EQ(rows, 2) << markdown;
  const nlohmann::json report = read_json(out / "report.json");
  ASSERT_EQ(report.at("points").size(), 2u);
  for (const nlohmann::json& point : report.at("points")) {
    const nlohmann::json own = read_json(out / point.at("folder").get<std::string>() / "metrics.json");
    // The masks written are at the checkpoint's threshold: the table holds their metrics, and
    // the argmax ones beside them.
    ASSERT_TRUE(own.contains("decision")) << own.dump();
    EXPECT_EQ(point.at("person"), own.at("decision").at("person"));
    EXPECT_EQ(point.at("argmax_person"), own.at("person"));
    EXPECT_EQ(point.at("person_threshold"), own.at("decision").at("person_threshold"));
    EXPECT_EQ(point.at("frames"), own.at("frames"));
    // The person stands in the open: the oracle finds most of it.
    EXPECT_EQ(point.at("oracle_dice"), own.at("resolution_oracle").at("person").at("dice"));
    EXPECT_GT(point.at("oracle_dice").get<double>(), 0.5) << own.dump();
    EXPECT_LE(point.at("oracle_dice").get<double>(), 1.0);
    EXPECT_EQ(point.at("person_points_median"), own.at("person_points_per_frame").at("median"));
  }
  // Twice as far, fewer radar points on the person (the radar equation and the beam spread).
  EXPECT_GT(report.at("points")[0].at("person_points_median").get<int>(),
            report.at("points")[1].at("person_points_median").get<int>());
  EXPECT_EQ(report.at("points")[0].at("values").at("distance_m"), "6");
  EXPECT_THAT(read_text(out / "report.html"), HasSubstr("<table>"));
}

// The job-array form of a sweep: each point run alone (--point K, in any order), then --report,
// gives the report of the whole run; a report before every point has run, or a point the sweep
// lacks, is refused.
TEST_F(RunCommand, PointsRunOneByOneThenReportedEqualTheWholeSweep) {
  TempDir tmp;
  const fs::path sweep = tmp / "two_points.yaml";
  write_text(sweep, "version: 1\nbase: " + kScene.string() +
                        "\nframes: 3\nvary:\n  - key: people[0].position_m[0]\n    values: [6, 12]\n    label: distance_m\n");
  const std::string stress = "stress " + quote(sweep) + " --checkpoint " + quote(checkpoint()) + " --threads 2 --out ";
  ASSERT_EQ(run_radar4d(stress + quote(tmp / "whole"), 300).exit_code, 0);

  const fs::path tasks = tmp / "tasks";
  const CommandResult second = run_radar4d(stress + quote(tasks) + " --point 2", 300);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_THAT(second.out, HasSubstr("point 2 of 2 done"));
  EXPECT_FALSE(fs::exists(tasks / "report.md"));
  const CommandResult early = run_radar4d(stress + quote(tasks) + " --report");
  EXPECT_EQ(early.exit_code, 2);
  EXPECT_THAT(early.err, HasSubstr("point 1 (distance_m = 6) has not run"));
  const CommandResult beyond = run_radar4d(stress + quote(tasks) + " --point 3");
  EXPECT_EQ(beyond.exit_code, 2);
  EXPECT_THAT(beyond.err, HasSubstr("--point 3"));
  ASSERT_EQ(run_radar4d(stress + quote(tasks) + " --point 1", 300).exit_code, 0);
  const CommandResult report = run_radar4d(stress + quote(tasks) + " --report", 300);
  ASSERT_EQ(report.exit_code, 0) << report.err;

  const nlohmann::json whole = read_json(tmp / "whole" / "report.json");
  const nlohmann::json parts = read_json(tasks / "report.json");
  ASSERT_EQ(parts.at("points").size(), 2u);
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(parts.at("points")[p].at("person"), whole.at("points")[p].at("person")) << p;
    EXPECT_EQ(parts.at("points")[p].at("values"), whole.at("points")[p].at("values")) << p;
  }
  const auto table = [](const std::string& markdown) {
    return markdown.substr(markdown.find("| distance_m"), markdown.find("\n![") - markdown.find("| distance_m"));
  };
  EXPECT_EQ(table(read_text(tasks / "report.md")), table(read_text(tmp / "whole" / "report.md")));
  EXPECT_TRUE(fs::is_regular_file(tasks / "worst-2.png"));

  // A point run before the resolution oracle and the point counts existed reports them as n/a.
  const fs::path first_metrics = tasks / parts.at("points")[0].at("folder").get<std::string>() / "metrics.json";
  nlohmann::json older = read_json(first_metrics);
  older.erase("resolution_oracle");
  older.erase("person_points_per_frame");
  write_text(first_metrics, older.dump(2));
  const CommandResult old_report = run_radar4d(stress + quote(tasks) + " --report", 300);
  ASSERT_EQ(old_report.exit_code, 0) << old_report.err;
  EXPECT_THAT(read_text(tasks / "report.md"), HasSubstr(" | n/a | n/a |"));
  const nlohmann::json old_points = read_json(tasks / "report.json").at("points");
  EXPECT_FALSE(old_points[0].contains("oracle_dice"));
  EXPECT_TRUE(old_points[1].contains("oracle_dice"));
}

TEST_F(RunCommand, BadSweepsAreExitCode2NamingTheFileAndLineBeforeAnythingRuns) {
  TempDir tmp;
  auto stress = [&](const std::string& name, const std::string& vary) {
    write_text(tmp / name, "version: 1\nbase: " + kScene.string() + "\nframes: 3\nvary:\n" + vary);
    return run_radar4d("stress " + quote(tmp / name) + " --checkpoint " + quote(checkpoint()) + " --out " +
                       quote(tmp / ("out-" + name)));
  };
  const CommandResult index = stress("index.yaml", "  - key: people[4].position_m[0]\n    values: [1, 2]\n");
  EXPECT_EQ(index.exit_code, 2);
  EXPECT_THAT(index.err, HasSubstr("index.yaml:5: "));
  EXPECT_THAT(index.err, HasSubstr("people[4]"));
  const CommandResult key = stress("key.yaml", "  - key: people[0].position_m[0]\n    values: [1, 2]\n    colour: red\n");
  EXPECT_EQ(key.exit_code, 2);
  EXPECT_THAT(key.err, HasSubstr("key.yaml:"));
  EXPECT_THAT(key.err, HasSubstr("colour"));
  // The second point's action is not a clip of the mesh: found before the first point runs.
  const CommandResult clip = stress("clip.yaml", "  - key: people[0].action\n    values: [stand, fly]\n");
  EXPECT_EQ(clip.exit_code, 2);
  EXPECT_THAT(clip.err, HasSubstr("clip.yaml, point 2 (people[0].action = fly)"));
  for (const char* name : {"index.yaml", "key.yaml", "clip.yaml"}) EXPECT_FALSE(fs::exists(tmp / (std::string("out-") + name)));
}

}  // namespace
}  // namespace radar4d::testing
