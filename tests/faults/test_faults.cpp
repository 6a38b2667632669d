// Faults (issue 9): a run killed with SIGKILL and resumed, and a disk that fills up.
// - generate killed at a random frame and resumed gives the bytes of one uninterrupted run
//   (tests/app/test_generate.cpp kills it at a fixed one);
// - train killed at random steps, twice, and resumed each time continues from its last
//   checkpoint (or starts again when killed before its first) and ends where an uninterrupted
//   run ends (the same log and checkpoint bytes);
// - generate and train on a full disk (an injected ENOSPC after N bytes, tests/faults/
//   fail_writes.cpp) exit 1 naming the file and the reason, and leave no file that is not whole:
//   every .npy, .json and checkpoint left loads, and no temporary remains. A generate resumed
//   once there is room again finishes the same dataset.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "tests/support/cli_support.hpp"

namespace radar4d::testing {
namespace {

using ::testing::HasSubstr;

const fs::path kScene = fs::path(RADAR4D_SOURCE_DIR) / "scenes" / "yard_demo.yaml";
constexpr const char* kFailWrites = RADAR4D_FAIL_WRITES_LIBRARY;

std::string generate_args(const fs::path& out) {
  return "generate " + quote(kScene) + " --frames 6 --threads 1 --out " + quote(out);
}

std::string train_args(const fs::path& dataset, const fs::path& out) {
  return "train " + quote(dataset) +
         " --model tmva4d-cnn-3 --width 0.0625 --batch 2 --lr 1e-2 --loss wce --max-steps 8 --val-every 2 --seed 5 "
         "--threads 1 --out " + quote(out);
}

std::string with_full_disk_after(long long bytes, const std::string& command) {
  return "LD_PRELOAD=" + quote(kFailWrites) + " RADAR4D_FAIL_WRITES_AFTER_BYTES=" + std::to_string(bytes) + " " + command;
}

// Every .npy loads in NumPy, every .json parses, no temporary (".<name>.tmp") is left.
void expect_only_whole_files(const fs::path& root) {
  const std::string script =
      "import json, os, sys, numpy as np\n"
      "bad = []\n"
      "for d, _, files in os.walk(sys.argv[1]):\n"
      "    for f in files:\n"
      "        p = os.path.join(d, f)\n"
      "        try:\n"
      "            if f.endswith('.tmp'): raise ValueError('temporary left')\n"
      "            if f.endswith('.npy'): np.load(p)\n"
      "            if f.endswith('.json'): json.load(open(p))\n"
      "        except Exception as e:\n"
      "            bad.append(p + ': ' + str(e))\n"
      "print('\\n'.join(bad) if bad else 'whole')\n";
  const fs::path file = root.parent_path() / "check_whole.py";
  write_text(file, script);
  const CommandResult check = run_command(quote(RADAR4D_PYTHON) + " " + quote(file) + " " + quote(root));
  EXPECT_EQ(check.out, "whole\n") << check.err;
}

void expect_same_tree(const fs::path& expected, const fs::path& actual) {
  const auto a = read_tree(expected);
  const auto b = read_tree(actual);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(b.at(name) == bytes) << name << " differs";
  }
}

// Starts `command` in the background and SIGKILLs it once `count_command` prints at least
// `count` (or when it ended by itself); prints "killed" when it was killed.
CommandResult kill_when(const std::string& command, const std::string& count_command, int count) {
  const std::string script = command + " >/dev/null 2>&1 & pid=$!; "
                             "for i in $(seq 1 6000); do n=$(" + count_command + "); "
                             "[ \"$n\" -ge " + std::to_string(count) + " ] && break; "
                             "kill -0 $pid 2>/dev/null || break; sleep 0.01; done; "
                             "kill -9 $pid 2>/dev/null && echo killed; wait $pid";
  return run_command(script);
}

std::string lines_of(const fs::path& file) { return "cat " + quote(file) + " 2>/dev/null | wc -l"; }

class Faults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir();
    reference_ = new CommandResult(run_radar4d(generate_args(tmp_->path() / "reference"), 300));
  }
  static void TearDownTestSuite() {
    delete reference_;
    delete tmp_;
  }
  void SetUp() override { ASSERT_EQ(reference_->exit_code, 0) << reference_->err; }
  static fs::path reference() { return tmp_->path() / "reference"; }
  static TempDir* tmp_;
  static CommandResult* reference_;
};
TempDir* Faults::tmp_ = nullptr;
CommandResult* Faults::reference_ = nullptr;

TEST_F(Faults, GenerateKilledAtARandomFrameAndResumedEqualsTheUninterruptedRun) {
  TempDir tmp;
  std::mt19937 pick(std::random_device{}());
  const int records = 1 + static_cast<int>(pick() % 4);  // frames finished before the kill
  std::printf("[ faults ] generate killed after %d finished frames\n", records);
  const fs::path out = tmp / "killed";
  // A frame is finished when its record is written (docs/datasets.md, "Shards and resume").
  const std::string finished_frames =
      "find " + quote(out / "Dataset4d" / ".radar4d" / "frames") + " -name '*.json' 2>/dev/null | wc -l";
  const CommandResult killed = kill_when(quote(RADAR4D_BINARY) + " " + generate_args(out), finished_frames, records);
  ASSERT_THAT(killed.out, HasSubstr("killed")) << "the run ended before it could be killed";
  const CommandResult resumed = run_radar4d(generate_args(out) + " --resume", 300);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  expect_same_tree(reference(), out);
}

TEST_F(Faults, TrainKilledTwiceAtRandomStepsContinuesFromItsLastCheckpoint) {
  TempDir tmp;
  const fs::path dataset = reference();
  const fs::path whole = tmp / "whole";
  const CommandResult uninterrupted = run_radar4d(train_args(dataset, whole), 300);
  ASSERT_EQ(uninterrupted.exit_code, 0) << uninterrupted.err;

  std::mt19937 pick(std::random_device{}());
  const int first = 2 + static_cast<int>(pick() % 3);   // log.csv lines (header + steps) at the first kill;
                                                        // 2 kills it before its first checkpoint (step 2)
  const int second = first + 2 + static_cast<int>(pick() % 3);
  std::printf("[ faults ] train killed at log lines %d and %d\n", first, second);
  const fs::path run = tmp / "killed";
  const std::string start = quote(RADAR4D_BINARY) + " " + train_args(dataset, run);
  ASSERT_THAT(kill_when(start, lines_of(run / "log.csv"), first).out, HasSubstr("killed"));
  if (fs::exists(run / "last.ckpt")) {
    ASSERT_THAT(kill_when(start + " --resume", lines_of(run / "log.csv"), second).out, HasSubstr("killed"));
  }
  // Killed before its first checkpoint, the resumed run starts again from step 0 (and says so).
  const bool had_checkpoint = fs::exists(run / "last.ckpt");
  const CommandResult finished = run_radar4d(train_args(dataset, run) + " --resume", 300);
  ASSERT_EQ(finished.exit_code, 0) << finished.err;
  EXPECT_EQ(finished.err.find("stopped before its first checkpoint") != std::string::npos, !had_checkpoint) << finished.err;
  EXPECT_EQ(read_bytes(run / "log.csv"), read_bytes(whole / "log.csv"));
  EXPECT_TRUE(read_bytes(run / "last.ckpt") == read_bytes(whole / "last.ckpt")) << "last.ckpt differs";
  EXPECT_TRUE(read_bytes(run / "best.ckpt") == read_bytes(whole / "best.ckpt")) << "best.ckpt differs";
}

TEST_F(Faults, GenerateOnAFullDiskExitsOneAndLeavesOnlyWholeFiles) {
  TempDir tmp;
  const fs::path out = tmp / "full";
  // A frame writes about 2.6 MB: the disk fills during the second.
  const CommandResult full = run_command(with_full_disk_after(4'000'000, quote(RADAR4D_BINARY) + " " + generate_args(out)));
  EXPECT_EQ(full.exit_code, 1) << full.out << full.err;
  EXPECT_THAT(full.err, HasSubstr("No space left on device"));
  EXPECT_THAT(full.err, HasSubstr(out.string()));
  EXPECT_FALSE(fs::exists(out / "Dataset4d" / "data_seq_ref.json")) << "a full disk finished the dataset";
  expect_only_whole_files(out);
  // Room again: the resumed run finishes the same dataset.
  const CommandResult resumed = run_radar4d(generate_args(out) + " --resume", 300);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  expect_same_tree(reference(), out);
}

TEST_F(Faults, TrainOnAFullDiskExitsOneAndLeavesNoBrokenCheckpoint) {
  TempDir tmp;
  const fs::path run = tmp / "full";
  // Enough for log.csv, not for the first checkpoint.
  const CommandResult full =
      run_command(with_full_disk_after(20'000, quote(RADAR4D_BINARY) + " " + train_args(reference(), run)));
  EXPECT_EQ(full.exit_code, 1) << full.out << full.err;
  EXPECT_THAT(full.err, HasSubstr("No space left on device"));
  for (const char* file : {"last.ckpt", "best.ckpt"}) {
    if (!fs::exists(run / file)) continue;
    const CommandResult show = run_radar4d("models show " + quote(run / file));
    EXPECT_EQ(show.exit_code, 0) << file << " is left broken: " << show.err;
  }
  expect_only_whole_files(run);
}

}  // namespace
}  // namespace radar4d::testing
