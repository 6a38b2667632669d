// `radar4d train`, `eval` and `infer` end to end on synthetic datasets made with the real CLI:
// the acceptance run (CNN-3 at width 1/8 reaches person Dice ≥ 0.9 on the 20-frame dataset it
// was trained on), the metrics file against the printed table and its per-tag breakdown, the
// predictions NumPy reads, inference on `simulate` output, byte-identical reruns, a resumed run
// equal to an uninterrupted one, and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <regex>

#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

using ::testing::HasSubstr;

const fs::path kScenes = fs::path(RADAR4D_SOURCE_DIR) / "scenes";
const fs::path kPredictionChecker = fs::path(RADAR4D_SOURCE_DIR) / "tests/app/check_predictions.py";
const fs::path kOraclePeer = fs::path(RADAR4D_SOURCE_DIR) / "tests/infer/metrics/resolution_oracle_peer.py";
const fs::path kThresholdPeer = fs::path(RADAR4D_SOURCE_DIR) / "tests/app/threshold_peer.py";

// The acceptance run's options, chosen from measured runs on this dataset (2-core machine shared
// with other work): Adam at 1e-2 decayed ×0.8 every 2 epochs with batch 2 reaches person Dice
// 0.91–0.92 by step 90 and 0.92–0.94 by step 126 (seeds 1 and 2); one thread, because the bound
// is on CPU time and a second thread buys less than it costs. Flips are off: 18 samples of one
// standing person leave nothing for mirrors to teach. Its CPU time (95–125 s measured) is printed,
// not asserted: tests never assert timings.
//
// The sanitized build (RADAR4D_SANITIZE) runs these commands to find memory errors and undefined
// behaviour, not to measure how well 14 epochs train: there it trains 2 epochs on 8 frames (the
// same code, 6 steps instead of 126, validating every 3) and leaves the Dice bound to the main
// build.
#ifdef RADAR4D_SANITIZED_TESTS
constexpr bool kFullTraining = false;
constexpr int kDataFrames = 8;
#else
constexpr bool kFullTraining = true;
constexpr int kDataFrames = 20;
#endif
constexpr int kDataSamples = kDataFrames - 2;  // T = 3: each sample needs two earlier frames
const std::string kAcceptanceOptions =
    std::string("--model tmva4d-cnn-3 --width 0.125 --batch 2 --lr 1e-2 --lr-decay 0.8 --lr-decay-epochs 2 ") +
    "--loss wce_w10sdice --flips none --seed 1 --threads 1 " + (kFullTraining ? "--epochs 14 --val-every 42" : "--epochs 2 --val-every 3");
// A few steps of a small run, for the determinism, resume and option tests.
std::string short_options(const std::string& learning_rate = "1e-3") {
  return "--model tmva4d-cnn-3 --width 0.0625 --batch 2 --seed 5 --threads 1 --lr " + learning_rate;
}

double children_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

nlohmann::json read_json(const fs::path& file) { return nlohmann::json::parse(read_text(file)); }

// `data`: one scene of 20 frames (18 samples at T = 3; 8 frames sanitized), all Train. `mixed`:
// two scenes of 5 frames (3 samples each) with different environment tags, all Train, for the
// breakdown by tag and the short runs.
CommandResult generate_data(const fs::path& out) {
  return run_radar4d("generate " + quote(kScenes / "tent_dust_stand_clear.yaml") +
                         " --frames " + std::to_string(kDataFrames) + " --split-ratios 1,0,0 --threads 2 --out " + quote(out),
                     300);
}
CommandResult generate_mixed(const fs::path& out) {
  return run_radar4d("generate " + quote(kScenes / "tent_dust_stand_clear.yaml") + " " +
                         quote(kScenes / "mine_smoke_stand_clear.yaml") +
                         " --frames 5 --split-ratios 1,0,0 --threads 2 --out " + quote(out),
                     300);
}

// ctest runs every test case in a process of its own, so the acceptance run and all that uses its
// checkpoint are one test case: the training is done once.
class AcceptanceRun : public ::testing::Test {
 protected:
  void SetUp() override {
    const CommandResult data = generate_data(data_dir());
    ASSERT_EQ(data.exit_code, 0) << data.err;
    const CommandResult mixed = generate_mixed(mixed_dir());
    ASSERT_EQ(mixed.exit_code, 0) << mixed.err;
    const double cpu_before = children_cpu_seconds();
    trained_ = run_radar4d("train " + quote(data_dir()) + " " + kAcceptanceOptions + " --out " + quote(run_dir()), 900);
    cpu_s_ = children_cpu_seconds() - cpu_before;
    std::printf("[ acceptance ] radar4d train (tmva4d-cnn-3, width 0.125, %d frames): %.1f s of CPU time\n", kDataFrames, cpu_s_);
    ASSERT_EQ(trained_.exit_code, 0) << trained_.err;
  }
  fs::path data_dir() const { return tmp_ / "data"; }
  fs::path mixed_dir() const { return tmp_ / "mixed"; }
  fs::path run_dir() const { return tmp_ / "run"; }
  fs::path checkpoint() const { return run_dir() / "best.ckpt"; }

  void check_person_dice_on_the_training_set() const;
  void check_eval_table_and_tags() const;
  void check_infer_on_the_dataset() const;
  void check_infer_on_simulate_output() const;
  void check_decision_threshold() const;
  // The person threshold train recorded in best.ckpt, as its summary gives it, and as text.
  double person_threshold() const {
    return read_json(run_dir() / "summary.json").at("best").at("decision").at("person_threshold").get<double>();
  }
  std::string person_threshold_text() const {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", person_threshold());
    return text;
  }

  TempDir tmp_;
  CommandResult trained_;
  double cpu_s_ = 0.0;
};

TEST_F(AcceptanceRun, Cnn3ReachesPersonDice09AndItsCheckpointEvaluatesAndInfers) {
  {
    SCOPED_TRACE("acceptance");
    check_person_dice_on_the_training_set();
  }
  {
    SCOPED_TRACE("eval table and --by");
    check_eval_table_and_tags();
  }
  {
    SCOPED_TRACE("infer on a Dataset4d");
    check_infer_on_the_dataset();
  }
  {
    SCOPED_TRACE("infer on simulate output");
    check_infer_on_simulate_output();
  }
  {
    SCOPED_TRACE("the person decision threshold");
    check_decision_threshold();
  }
}

void AcceptanceRun::check_person_dice_on_the_training_set() const {
  for (const char* file : {"best.ckpt", "last.ckpt", "last.optimizer.pt", "log.csv", "curves.png", "summary.json"}) {
    EXPECT_TRUE(fs::is_regular_file(run_dir() / file)) << file;
  }
  const nlohmann::json summary = read_json(run_dir() / "summary.json");
  EXPECT_EQ(summary.at("validation_split"), "Train") << "the dataset has no Validation sequence";
  EXPECT_THAT(trained_.err, HasSubstr("validating on the Train split"));
  EXPECT_EQ(summary.at("train_samples"), kDataSamples) << kDataFrames << " frames, T = 3";

  const fs::path metrics_file = tmp_.path() / "metrics-train.json";
  const CommandResult eval = run_radar4d("eval " + quote(data_dir()) + " --checkpoint " + quote(checkpoint()) +
                                         " --split Train --threads 1 --out " + quote(metrics_file));
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const nlohmann::json metrics = read_json(metrics_file);
  const double dice = metrics.at("person").at("dice").get<double>();
  std::printf("[ acceptance ] person Dice on Train %.4f (IoU %.4f, precision %.4f, recall %.4f) after %.1f s of CPU time\n",
              dice, metrics.at("person").at("iou").get<double>(), metrics.at("person").at("precision").get<double>(),
              metrics.at("person").at("recall").get<double>(), cpu_s_);
  if (kFullTraining) {
    EXPECT_GE(dice, 0.9) << eval.out;
  }
  EXPECT_EQ(metrics.at("frames"), kDataSamples);
}

void AcceptanceRun::check_eval_table_and_tags() const {
  const fs::path metrics_file = tmp_.path() / "by" / "metrics.json";
  const CommandResult eval = run_radar4d("eval " + quote(mixed_dir()) + " --checkpoint " + quote(checkpoint()) +
                                         " --split all --by environment --by action --batch 2 --threads 1 --out " +
                                         quote(metrics_file));
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const nlohmann::json metrics = read_json(metrics_file);
  for (const char* cls : {"person", "background"}) {
    for (const char* key : {"dice", "iou", "precision", "recall"}) {
      const double value = metrics.at(cls).at(key).get<double>();
      EXPECT_GE(value, 0.0) << cls << " " << key;
      EXPECT_LE(value, 1.0) << cls << " " << key;
    }
  }
  // The table's "all" row holds the file's person figures, to the four decimals printed.
  std::smatch row;
  ASSERT_TRUE(std::regex_search(eval.out, row, std::regex(R"(\nall\s+(\d+)\s+([0-9.]+)\s+([0-9.]+)\s+([0-9.]+)\s+([0-9.]+))")))
      << eval.out;
  EXPECT_EQ(std::stoi(row[1]), metrics.at("frames").get<int>());
  EXPECT_NEAR(std::stod(row[2]), metrics.at("person").at("dice").get<double>(), 5e-5);
  EXPECT_NEAR(std::stod(row[3]), metrics.at("person").at("iou").get<double>(), 5e-5);
  EXPECT_NEAR(std::stod(row[4]), metrics.at("person").at("precision").get<double>(), 5e-5);
  EXPECT_NEAR(std::stod(row[5]), metrics.at("person").at("recall").get<double>(), 5e-5);
  // Per tag: the values of the two scenes, frames adding up to the total.
  const nlohmann::json& environment = metrics.at("by").at("environment");
  EXPECT_TRUE(environment.contains("tent") && environment.contains("mine")) << environment.dump();
  for (const char* tag : {"environment", "action"}) {
    int frames = 0;
    for (const auto& [value, entry] : metrics.at("by").at(tag).items()) {
      frames += entry.at("frames").get<int>();
      EXPECT_THAT(eval.out, HasSubstr(std::string(tag) + "=" + value));
    }
    EXPECT_EQ(frames, metrics.at("frames").get<int>()) << tag;
  }
  EXPECT_EQ(metrics.at("frames"), 6) << "two sequences of 5 frames, T = 3";
  EXPECT_EQ(metrics.at("by").at("action").at("stand").at("frames"), 6);

  // The resolution oracle: in the table's "all" row, in the file for the split and each tag value,
  // and the same as the NumPy oracle computes from the split's evaluated annotations.
  const nlohmann::json& oracle = metrics.at("resolution_oracle");
  std::smatch oracle_row;
  // (the row's last two columns, after the threshold's)
  ASSERT_TRUE(std::regex_search(eval.out, oracle_row, std::regex(R"(\nall(?:\s+[0-9.]+)*\s+([0-9.]+)\s+([0-9.]+)\n)"))) << eval.out;
  EXPECT_NEAR(std::stod(oracle_row[1]), oracle.at("person").at("dice").get<double>(), 5e-5);
  EXPECT_NEAR(std::stod(oracle_row[2]), oracle.at("person").at("iou").get<double>(), 5e-5);
  for (const auto& [value, entry] : metrics.at("by").at("environment").items()) {
    const double dice = entry.at("resolution_oracle").at("person").at("dice").get<double>();
    EXPECT_GT(dice, 0.0) << value;
    EXPECT_LE(dice, 1.0) << value;
  }
  const CommandResult peer = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kOraclePeer) + " dataset " +
                                         quote(mixed_dir() / "Dataset4d") + " all 3");
  ASSERT_EQ(peer.exit_code, 0) << peer.err;
  const nlohmann::json peer_best = nlohmann::json::parse(peer.out).at("best");
  EXPECT_EQ(oracle.at("threshold").get<double>(), peer_best.at("threshold").get<double>());
  EXPECT_NEAR(oracle.at("person").at("dice").get<double>(), peer_best.at("dice").get<double>(), 1e-12);
  EXPECT_NEAR(oracle.at("person").at("iou").get<double>(), peer_best.at("iou").get<double>(), 1e-12);

  // Without --out the metrics go beside the checkpoint.
  const CommandResult beside =
      run_radar4d("eval " + quote(data_dir()) + " --checkpoint " + quote(checkpoint()) + " --split Train --threads 1");
  ASSERT_EQ(beside.exit_code, 0) << beside.err;
  EXPECT_TRUE(fs::is_regular_file(run_dir() / "metrics-Train.json"));
}

void AcceptanceRun::check_infer_on_the_dataset() const {
  const fs::path out = tmp_.path() / "predictions";
  const CommandResult infer =
      run_radar4d("infer " + quote(data_dir()) + " --checkpoint " + quote(checkpoint()) + " --threads 1 --out " + quote(out));
  ASSERT_EQ(infer.exit_code, 0) << infer.err;
  const std::vector<std::string> files = list_tree(out);
  EXPECT_EQ(files.size(), 2u * kDataSamples) << kDataSamples << " samples, two files each";
  EXPECT_TRUE(fs::is_regular_file(out / "tent_dust_stand_clear" / "000002.mask.png"));
  EXPECT_FALSE(fs::exists(out / "tent_dust_stand_clear" / "000001.mask.png")) << "frame 1 has one predecessor only";
  // The masks are the checkpoint's decision: person above its threshold.
  const CommandResult check = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kPredictionChecker) + " " + quote(out) +
                                          " " + person_threshold_text());
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_THAT(check.out, HasSubstr("ok " + std::to_string(kDataSamples) + " predictions"));
}

void AcceptanceRun::check_infer_on_simulate_output() const {
  // Named as the dataset's sequence, so the predictions can be compared file for file.
  const fs::path simulated = tmp_.path() / "sim" / "tent_dust_stand_clear";
  const CommandResult sim =
      run_radar4d("simulate " + quote(kScenes / "tent_dust_stand_clear.yaml") + " --frames 4 --out " + quote(simulated), 300);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const fs::path out = tmp_.path() / "sim-predictions";
  const CommandResult infer =
      run_radar4d("infer " + quote(simulated) + " --checkpoint " + quote(checkpoint()) + " --threads 1 --out " + quote(out));
  ASSERT_EQ(infer.exit_code, 0) << infer.err;
  EXPECT_THAT(infer.out, HasSubstr("2 frames predicted"));
  EXPECT_FALSE(fs::exists(out / ".radar4d-projected")) << "the projected copy is removed";
  const CommandResult check = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kPredictionChecker) + " " + quote(out) +
                                          " " + person_threshold_text());
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_THAT(check.out, HasSubstr("ok 2 predictions"));
  // Projected as the training set was, the simulated frames are the dataset's, and so are the
  // predictions (same scene, seed and frames).
  const fs::path dataset_predictions = tmp_.path() / "predictions";  // check_infer_on_the_dataset's
  for (const std::string& file : list_tree(out)) {
    ASSERT_TRUE(fs::exists(dataset_predictions / file)) << file;
    EXPECT_TRUE(read_bytes(out / file) == read_bytes(dataset_predictions / file)) << file;
  }
}

void AcceptanceRun::check_decision_threshold() const {
  // train chose the threshold on its validation split (Train here) at the best step, from the grid.
  const nlohmann::json summary = read_json(run_dir() / "summary.json");
  const nlohmann::json& decision = summary.at("best").at("decision");
  EXPECT_EQ(decision.at("chosen_on"), "Train");
  EXPECT_EQ(decision.at("step"), summary.at("best").at("step"));
  const double threshold = person_threshold();
  EXPECT_NEAR(threshold * 20, std::round(threshold * 20), 1e-9) << "a twentieth";
  std::printf("[ acceptance ] person threshold %.2f: Dice %.4f (argmax %.4f)\n", threshold,
              decision.at("person_dice").get<double>(), decision.at("argmax_person_dice").get<double>());

  // eval with the checkpoint's threshold, validation's batch size, choosing one on the same split.
  const fs::path metrics_file = tmp_.path() / "decision" / "metrics.json";
  const fs::path chosen = tmp_.path() / "decision" / "chosen.ckpt";
  const CommandResult eval = run_radar4d("eval " + quote(data_dir()) + " --checkpoint " + quote(checkpoint()) +
                                         " --split Train --batch 2 --threads 1 --out " + quote(metrics_file) +
                                         " --choose-threshold " + quote(chosen));
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const nlohmann::json metrics = read_json(metrics_file);
  ASSERT_TRUE(metrics.contains("decision")) << metrics.dump();
  EXPECT_EQ(metrics.at("decision").at("person_threshold").get<double>(), threshold);
  EXPECT_EQ(metrics.at("decision").at("source"), "checkpoint");
  EXPECT_NEAR(metrics.at("decision").at("person").at("dice").get<double>(), decision.at("person_dice").get<double>(), 1e-12)
      << "the same split, network and batches as train's validation";
  EXPECT_NEAR(metrics.at("person").at("dice").get<double>(), decision.at("argmax_person_dice").get<double>(), 1e-12);
  // The sweep's row at that threshold (counted from the probabilities) is the decision's masks' figure.
  const nlohmann::json& rows = metrics.at("thresholds");
  ASSERT_EQ(rows.size(), 19u);
  bool found = false;
  for (const nlohmann::json& row : rows) {
    if (row.at("threshold").get<double>() != threshold) continue;
    found = true;
    EXPECT_EQ(row.at("person"), metrics.at("decision").at("person"));
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(metrics.at("chosen_threshold").at("person_threshold").get<double>(), threshold) << "the split train chose on";
  // The table: the threshold's columns, and the choice.
  EXPECT_THAT(eval.out, HasSubstr("dice@"));
  EXPECT_THAT(eval.out, HasSubstr("chosen person threshold"));
  std::smatch row;
  ASSERT_TRUE(std::regex_search(eval.out, row, std::regex(R"(\nall(\s+[0-9.]+){5}\s+([0-9.]+)\s+([0-9.]+)\s+[0-9.]+\s+[0-9.]+\n)")))
      << eval.out;
  EXPECT_NEAR(std::stod(row[2]), metrics.at("decision").at("person").at("dice").get<double>(), 5e-5);
  EXPECT_NEAR(std::stod(row[3]), metrics.at("decision").at("person").at("iou").get<double>(), 5e-5);

  // The chosen checkpoint records its choice; --threshold argmax ignores it and leaves the paper's figures.
  const CommandResult shown = run_radar4d("models show " + quote(chosen));
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  const nlohmann::json meta = nlohmann::json::parse(shown.out.substr(shown.out.find('{')));
  EXPECT_EQ(meta.at("decision").at("chosen_on"), "Train");
  EXPECT_EQ(meta.at("decision").at("person_threshold").get<double>(), threshold);
  const fs::path argmax_file = tmp_.path() / "decision" / "argmax.json";
  const CommandResult argmax = run_radar4d("eval " + quote(data_dir()) + " --checkpoint " + quote(chosen) +
                                           " --split Train --batch 2 --threads 1 --threshold argmax --out " + quote(argmax_file));
  ASSERT_EQ(argmax.exit_code, 0) << argmax.err;
  const nlohmann::json argmax_metrics = read_json(argmax_file);
  EXPECT_FALSE(argmax_metrics.contains("decision"));
  EXPECT_EQ(argmax_metrics.at("person"), metrics.at("person"));

  // Per threshold, NumPy's Dice from infer's probabilities (the same batches as eval's default).
  const fs::path sweep_file = tmp_.path() / "decision" / "sweep.json";
  const CommandResult sweep = run_radar4d("eval " + quote(data_dir()) + " --checkpoint " + quote(checkpoint()) +
                                          " --split Train --threads 1 --out " + quote(sweep_file));
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  const CommandResult peer = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kThresholdPeer) + " " +
                                         quote(tmp_.path() / "predictions") + " " + quote(data_dir() / "Dataset4d"));
  ASSERT_EQ(peer.exit_code, 0) << peer.err;
  const nlohmann::json expected = nlohmann::json::parse(peer.out);
  const nlohmann::json ours = read_json(sweep_file).at("thresholds");
  ASSERT_EQ(expected.size(), ours.size());
  for (std::size_t k = 0; k < ours.size(); ++k) {
    EXPECT_EQ(ours[k].at("threshold").get<double>(), expected[k].at("threshold").get<double>());
    EXPECT_NEAR(ours[k].at("person").at("dice").get<double>(), expected[k].at("dice").get<double>(), 1e-12)
        << "threshold " << expected[k].at("threshold");
  }

  // infer --threshold: masks at another threshold, and at argmax.
  for (const std::string& option : {std::string("0.3"), std::string("argmax")}) {
    const fs::path out = tmp_.path() / ("predictions-" + option);
    const CommandResult infer = run_radar4d("infer " + quote(data_dir()) + " --checkpoint " + quote(checkpoint()) +
                                            " --threads 1 --threshold " + option + " --out " + quote(out));
    ASSERT_EQ(infer.exit_code, 0) << infer.err;
    const CommandResult check = run_command(std::string(RADAR4D_PYTHON) + " " + quote(kPredictionChecker) + " " + quote(out) +
                                            (option == "argmax" ? std::string() : " " + option));
    EXPECT_EQ(check.exit_code, 0) << option << ": " << check.out << check.err;
  }
}

// The short runs share the small dataset, made per test process.
class ShortRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir();
    generated_ = new CommandResult(generate_mixed(mixed()));
  }
  static void TearDownTestSuite() {
    delete generated_;
    delete tmp_;
  }
  void SetUp() override { ASSERT_EQ(generated_->exit_code, 0) << generated_->err; }
  static fs::path mixed() { return tmp_->path() / "mixed"; }

  static TempDir* tmp_;
  static CommandResult* generated_;
};
TempDir* ShortRuns::tmp_ = nullptr;
CommandResult* ShortRuns::generated_ = nullptr;

TEST_F(ShortRuns, TheSameSeedGivesTheSameBytesAndAResumedRunEndsWhereTheUninterruptedOneDoes) {
  // Every run names the dataset and its output relative to the folder it runs in: the checkpoints
  // and summary record the dataset as given, not the absolute path of this machine.
  auto train = [](const std::string& options) {
    return run_radar4d_in(tmp_->path(), "train mixed " + short_options() + " --val-every 2 " + options, 300);
  };
  const fs::path a = tmp_->path() / "det-a", b = tmp_->path() / "det-b", resumed = tmp_->path() / "det-resumed";
  const CommandResult run_a = train("--max-steps 4 --out det-a");
  ASSERT_EQ(run_a.exit_code, 0) << run_a.err;
  EXPECT_EQ(read_json(a / "summary.json").at("dataset"), "mixed/Dataset4d");
  const CommandResult shown = run_radar4d("models show " + quote(a / "best.ckpt"));
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_THAT(shown.out, HasSubstr("\"dataset\": \"mixed/Dataset4d\""));
  const CommandResult run_b = train("--max-steps 4 --out det-b");
  ASSERT_EQ(run_b.exit_code, 0) << run_b.err;
  for (const char* file : {"log.csv", "best.ckpt", "last.ckpt"}) {
    EXPECT_TRUE(read_bytes(a / file) == read_bytes(b / file)) << file << " differs between two runs with one seed";
  }
  EXPECT_EQ(split_lines(read_text(a / "log.csv")).size(), 5u) << read_text(a / "log.csv");

  // Two steps, then --resume to four: the same log and checkpoints as the four-step run.
  const CommandResult first = train("--max-steps 2 --out det-resumed");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const CommandResult again = train("--max-steps 2 --out det-resumed");
  EXPECT_EQ(again.exit_code, 2) << "an occupied run folder needs --resume";
  EXPECT_THAT(again.err, HasSubstr("--resume"));
  const CommandResult rest = train("--max-steps 4 --resume --out det-resumed");
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  EXPECT_EQ(read_json(resumed / "summary.json").at("resumed_from_step"), 2);
  for (const char* file : {"log.csv", "best.ckpt", "last.ckpt"}) {
    EXPECT_TRUE(read_bytes(a / file) == read_bytes(resumed / file)) << file << " differs after resuming";
  }
  // Resuming with another recipe is refused.
  const CommandResult other = run_radar4d("train " + quote(mixed()) + " " + short_options("5e-4") +
                                          " --val-every 2 --max-steps 6 --resume --out " + quote(resumed));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr("learning_rate"));
}

// --by group: each sequence's split group, as the split groups them (its group tag, else its own
// name), so a scene and the twin whose tag names it are one row.
TEST_F(ShortRuns, EvalByGroupGivesEachSequencesSplitGroup) {
  TempDir tmp;
  const CommandResult one_step =
      run_radar4d("train " + quote(mixed()) + " " + short_options() + " --max-steps 1 --out " + quote(tmp / "run"), 300);
  ASSERT_EQ(one_step.exit_code, 0) << one_step.err;
  const std::string checkpoint = quote(tmp / "run" / "last.ckpt");
  auto groups_of = [&](const fs::path& dataset, const std::string& name) {
    const fs::path metrics_file = tmp / (name + ".json");
    const CommandResult eval = run_radar4d("eval " + quote(dataset) + " --checkpoint " + checkpoint +
                                           " --split Train --by group --threads 1 --out " + quote(metrics_file));
    EXPECT_EQ(eval.exit_code, 0) << eval.err;
    std::map<std::string, int> frames;
    if (eval.exit_code != 0) return frames;
    const nlohmann::json metrics = read_json(metrics_file);
    for (const auto& [group, entry] : metrics.at("by").at("group").items()) {
      frames[group] = entry.at("frames").get<int>();
      EXPECT_THAT(eval.out, HasSubstr("group=" + group));
    }
    return frames;
  };
  // As generated: both scenes are `_clear` twins, whose tags name the scenes they copy.
  const std::map<std::string, int> as_tagged = {{"mine_smoke_stand", 3}, {"tent_dust_stand", 3}};
  EXPECT_EQ(groups_of(mixed(), "as-tagged"), as_tagged);
  // The tent scene without the tag, and the mine scene's naming it: one group of both.
  const fs::path twinned = tmp / "twinned";
  fs::copy(mixed(), twinned, fs::copy_options::recursive);
  const fs::path tags_file = twinned / "Dataset4d" / "seq_tags.json";
  nlohmann::json tags = read_json(tags_file);
  ASSERT_TRUE(tags.contains("tent_dust_stand_clear") && tags.contains("mine_smoke_stand_clear")) << tags.dump();
  tags["tent_dust_stand_clear"].erase("group");
  tags["mine_smoke_stand_clear"]["group"] = "tent_dust_stand_clear";
  write_text(tags_file, tags.dump(2));
  const std::map<std::string, int> together = {{"tent_dust_stand_clear", 6}};
  EXPECT_EQ(groups_of(twinned, "twinned"), together);
}

TEST_F(ShortRuns, BadInputIsExitCode2NamingTheFileOrOption) {
  const std::string dataset = quote(mixed());
  auto expect_bad = [](const CommandResult& r, const std::string& named) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr("radar4d: error: "));
    EXPECT_THAT(r.err, HasSubstr(named));
  };
  TempDir tmp;
  const CommandResult one_step =
      run_radar4d("train " + dataset + " " + short_options() + " --max-steps 1 --out " + quote(tmp / "one-step"), 300);
  ASSERT_EQ(one_step.exit_code, 0) << one_step.err;
  const fs::path good = tmp / "one-step" / "last.ckpt";
  // A truncated checkpoint.
  const std::string bytes = read_bytes(good);
  const fs::path truncated = tmp / "truncated.ckpt";
  write_text(truncated, bytes.substr(0, bytes.size() / 2));
  expect_bad(run_radar4d("eval " + dataset + " --checkpoint " + quote(truncated) + " --split Train"), truncated.string());
  expect_bad(run_radar4d("infer " + dataset + " --checkpoint " + quote(truncated) + " --out " + quote(tmp / "p")),
             truncated.string());
  // Unknown and empty splits, unknown tags (the message lists the known ones).
  expect_bad(run_radar4d("eval " + dataset + " --checkpoint " + quote(good) + " --split Tset"), "Tset");
  expect_bad(run_radar4d("eval " + dataset + " --checkpoint " + quote(good) + " --split Test"), "no Test sequence");
  const CommandResult tag = run_radar4d("eval " + dataset + " --checkpoint " + quote(good) + " --split Train --by weather");
  expect_bad(tag, "weather");
  EXPECT_THAT(tag.err, HasSubstr("environment"));
  // A person threshold outside (0, 1), or not a number.
  for (const char* value : {"1.5", "0", "half"}) {
    expect_bad(run_radar4d("eval " + dataset + " --checkpoint " + quote(good) + " --split Train --threshold " + value),
               "--threshold");
    expect_bad(run_radar4d("infer " + dataset + " --checkpoint " + quote(good) + " --threshold " + value + " --out " +
                           quote(tmp / "p")),
               "--threshold");
  }
  EXPECT_FALSE(fs::exists(tmp / "p"));
  // Unknown variant, unknown loss, frames that do not fit, no CUDA.
  const std::string train = "train " + dataset + " --out " + quote(tmp / "r") + " --max-steps 1 ";
  expect_bad(run_radar4d(train + "--model tmva4d-cnn-4"), "tmva4d-cnn-4");
  expect_bad(run_radar4d(train + "--model tmva4d-cnn-3 --loss dice"), "--loss");
  expect_bad(run_radar4d(train + "--model tmva4d-cnn-3 --frames 5"), "--frames");
  expect_bad(run_radar4d(train + "--model tmva4d-cnn-3 --device cuda"), "--device cuda");
  // CNN-7 takes 7 frames; the sequences have 5.
  expect_bad(run_radar4d(train + "--model tmva4d-cnn-7 --width 0.0625"), "T = 7");
  EXPECT_FALSE(fs::exists(tmp / "r" / "log.csv"));
  // A dataset with one view file deleted.
  const fs::path broken = tmp / "broken";
  fs::copy(mixed(), broken, fs::copy_options::recursive);
  const fs::path view = broken / "Dataset4d" / "mine_smoke_stand_clear" / "elevation_doppler_processed" / "000003.npy";
  ASSERT_TRUE(fs::remove(view));
  expect_bad(run_radar4d("train " + quote(broken) + " " + short_options() + " --max-steps 1 --out " + quote(tmp / "r2")),
             view.string());
  expect_bad(run_radar4d("eval " + quote(broken) + " --checkpoint " + quote(good) + " --split Train"), view.string());
  // A metrics file whose folder cannot be made (below a regular file) is refused before the
  // evaluation, not after it: no table is printed.
  write_text(tmp / "file", "x");
  const fs::path unwritable = tmp / "file" / "metrics.json";
  const CommandResult metrics_out =
      run_radar4d("eval " + dataset + " --checkpoint " + quote(good) + " --split Train --out " + quote(unwritable));
  expect_bad(metrics_out, unwritable.string());
  EXPECT_THAT(metrics_out.err, HasSubstr("choose another --out"));
  EXPECT_THAT(metrics_out.out, ::testing::Not(HasSubstr("class person")));
}

}  // namespace
}  // namespace radar4d::testing
