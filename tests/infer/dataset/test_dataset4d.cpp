// The Dataset4d layout: .npy files NumPy reads as they are, the sequence split, the EA mask
// resize, statistics that add up exactly over frames, and the indices a finished dataset gets,
// checked by an independent NumPy reader (check_dataset4d.py).
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <random>

#include "core/error.hpp"
#include "core/frame_naming.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/dataset/npy.hpp"
#include "tests/support/test_support.hpp"

namespace radar4d::testing {
namespace {

using infer::Split;
using ::testing::HasSubstr;

TEST(Npy, WrittenArraysReadBackAndNumPyAgrees) {
  TempDir tmp;
  std::vector<double> values(3 * 4);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = 0.25 * static_cast<double>(i) - 1.0 / 3.0;
  infer::write_npy(tmp / "a.npy", {3, 4}, values);
  const auto back = infer::read_npy_f8(tmp / "a.npy");
  EXPECT_EQ(back.shape, (std::vector<std::size_t>{3, 4}));
  EXPECT_EQ(back.values, values);

  std::vector<float> probs = {0.5f, 0.25f, 1e-7f, 1.0f};
  infer::write_npy(tmp / "f.npy", {2, 2}, probs);
  EXPECT_EQ(infer::read_npy_f4(tmp / "f.npy").values, probs);

  // NumPy reads both with the expected dtype, shape and values.
  const std::string script =
      "import numpy as np, sys\n"
      "a = np.load(sys.argv[1]); f = np.load(sys.argv[2])\n"
      "assert a.dtype == np.dtype('<f8') and a.shape == (3, 4), (a.dtype, a.shape)\n"
      "assert f.dtype == np.dtype('<f4') and f.shape == (2, 2)\n"
      "assert a[2, 3] == 0.25 * 11 - 1.0 / 3.0 and f[1, 0] == np.float32(1e-7)\n"
      "print('ok')\n";
  write_text(tmp / "check.py", script);
  const CommandResult r = run_command(std::string(RADAR4D_PYTHON) + " " + quote(tmp / "check.py") + " " +
                                      quote(tmp / "a.npy") + " " + quote(tmp / "f.npy"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("ok"));
}

TEST(Npy, BadFilesAreInputErrorsNamingTheFile) {
  TempDir tmp;
  infer::write_npy(tmp / "good.npy", {2, 2}, std::vector<double>{1, 2, 3, 4});
  const std::string good = read_text(tmp / "good.npy");
  write_text(tmp / "truncated.npy", good.substr(0, good.size() - 3));
  write_text(tmp / "longer.npy", good + "xxxxxxxx");
  write_text(tmp / "text.npy", "hello world, not numpy");
  for (const char* name : {"truncated.npy", "longer.npy", "text.npy", "missing.npy"}) {
    try {
      (void)infer::read_npy_f8(tmp / name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(name));
    }
  }
  // A float64 file is not float32.
  EXPECT_THROW((void)infer::read_npy_f4(tmp / "good.npy"), InputError);
}

// A version 1.0 file with `dict` as its header (padded, newline-ended) and `data` after it.
std::string npy_with_header(const std::string& dict, const std::string& data) {
  std::string header = dict;
  while ((10 + header.size() + 1) % 16 != 0) header += ' ';
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  return out + header + data;
}

TEST(Npy, HeadersParseInAnyKeyOrderQuoteAndSpacing) {
  TempDir tmp;
  const std::string eight_doubles(64, '\0');
  write_text(tmp / "a.npy", npy_with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 4), }", eight_doubles));
  write_text(tmp / "b.npy", npy_with_header("{ \"shape\" :(8,),\"fortran_order\":False , \"descr\":'<f8'}", eight_doubles));
  write_text(tmp / "c.npy", npy_with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (2L, 4L), }", eight_doubles));
  write_text(tmp / "scalar.npy", npy_with_header("{'descr': '<f8', 'fortran_order': False, 'shape': (), }", std::string(8, '\0')));
  EXPECT_EQ(infer::read_npy_f8(tmp / "a.npy").shape, (std::vector<std::size_t>{2, 4}));
  EXPECT_EQ(infer::read_npy_f8(tmp / "b.npy").shape, (std::vector<std::size_t>{8}));
  EXPECT_EQ(infer::read_npy_f8(tmp / "c.npy").shape, (std::vector<std::size_t>{2, 4}));
  EXPECT_EQ(infer::read_npy_f8(tmp / "scalar.npy").values.size(), 1u);
}

// Headers xtensor's parser read past the ends of (tests/fuzz/fuzz_npy found the first), and
// other malformed dicts: each an InputError saying what is wrong.
TEST(Npy, MalformedHeadersAreInputErrorsSayingWhy) {
  TempDir tmp;
  const std::vector<std::pair<std::string, std::string>> headers = {
      {"{'descr': '<f8', 'fortran_order': False, 'shape'() :, }", "expected ':'"},
      {"", "expected '{'"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (}", "expected a dimension"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2)", "expected ',' or '}'"},
      {"{'descr': '<f8', 'fortran_order': Maybe, 'shape': (2, 2)}", "expected True or False"},
      {"{'descr': '<f8, 'fortran_order': False, 'shape': (2, 2)}", "expected ',' or '}'"},
      {"{'descr': '<f8', 'shape': (2, 2)}", "the header needs 'descr', 'fortran_order' and 'shape'"},
      {"{'descr': '<f8', 'descr': '<f8', 'fortran_order': False, 'shape': (4,)}", "repeated key 'descr'"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (4,), 'extra': 1}", "unknown key 'extra'"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999999,)}", "dimension too large"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (4,)} x", "text after the header's dict"},
  };
  for (std::size_t i = 0; i < headers.size(); ++i) {
    const auto file = tmp / ("h" + std::to_string(i) + ".npy");
    write_text(file, npy_with_header(headers[i].first, std::string(32, '\0')));
    try {
      (void)infer::read_npy_f8(file);
      ADD_FAILURE() << headers[i].first << " was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("bad .npy header: " + headers[i].second)) << headers[i].first;
    }
  }
}

std::vector<infer::SequenceInfo> sequences(int count, std::size_t frames) {
  std::vector<infer::SequenceInfo> out;
  for (int i = 0; i < count; ++i) out.push_back({"seq_" + std::to_string(i), frames + static_cast<std::size_t>(i % 3), {}});
  return out;
}

// The fraction of all frames in each split.
std::map<Split, double> frame_fractions(const std::vector<infer::SequenceInfo>& seqs,
                                        const std::map<std::string, Split>& splits) {
  std::map<Split, double> frames;
  double total = 0;
  for (const auto& s : seqs) {
    frames[splits.at(s.name)] += static_cast<double>(s.frames);
    total += static_cast<double>(s.frames);
  }
  for (auto& [split, n] : frames) n /= total;
  return frames;
}

TEST(Splits, DeterministicBySequenceAndCloseToTheRatios) {
  const auto seqs = sequences(40, 100);
  const auto a = infer::assign_splits(seqs, {}, 7);
  EXPECT_EQ(a, infer::assign_splits(seqs, {}, 7));
  // The order scenes are given in does not matter.
  auto reversed = seqs;
  std::reverse(reversed.begin(), reversed.end());
  EXPECT_EQ(a, infer::assign_splits(reversed, {}, 7));
  // Another seed deals differently.
  EXPECT_NE(a, infer::assign_splits(seqs, {}, 8));

  auto fractions = frame_fractions(seqs, a);
  // Within one sequence's share of the targets.
  EXPECT_NEAR(fractions[Split::kTrain], 0.563, 0.03);
  EXPECT_NEAR(fractions[Split::kValidation], 0.165, 0.03);
  EXPECT_NEAR(fractions[Split::kTest], 0.272, 0.03);
}

TEST(Splits, ThreeSequencesGetOneSplitEachAndZeroRatiosGetNone) {
  const auto a = infer::assign_splits(sequences(3, 10), {}, 1);
  std::set<Split> used;
  for (const auto& [name, split] : a) used.insert(split);
  EXPECT_EQ(used.size(), 3u);

  const auto b = infer::assign_splits(sequences(10, 10), {0.5, 0.0, 0.5}, 1);
  for (const auto& [name, split] : b) EXPECT_NE(split, Split::kValidation) << name;
  EXPECT_THROW((void)infer::assign_splits(sequences(3, 10), {0, 0, 0}, 1), std::invalid_argument);
}

TEST(Splits, SequencesOfOneGroupShareASplitAndUngroupedOnesDealAsBefore) {
  auto seqs = sequences(30, 100);
  const auto ungrouped = infer::assign_splits(seqs, {}, 3);
  // Ten sequences tagged into two groups of five: each group lands in one split, whole.
  for (int i = 0; i < 10; ++i) seqs[static_cast<std::size_t>(i)].tags["group"] = i < 5 ? "scene_a" : "scene_b";
  const auto grouped = infer::assign_splits(seqs, {}, 3);
  for (int i = 1; i < 5; ++i) {
    EXPECT_EQ(grouped.at("seq_" + std::to_string(i)), grouped.at("seq_0"));
    EXPECT_EQ(grouped.at("seq_" + std::to_string(i + 5)), grouped.at("seq_5"));
  }
  // Groups still fill the splits by frames: the Test share stays within one group's size (5 of
  // the 30 sequences, which have 100–102 frames each).
  EXPECT_NEAR(frame_fractions(seqs, grouped)[Split::kTest], 0.272, 5.0 / 30);
  // A group named like a sequence is that sequence's group: tagging a sequence with its own
  // name changes nothing.
  auto self_tagged = sequences(30, 100);
  for (auto& s : self_tagged) s.tags["group"] = s.name;
  EXPECT_EQ(infer::assign_splits(self_tagged, {}, 3), ungrouped);
}

// Five actions of eight sequences each (100–102 frames), dealt plainly and stratified by action.
std::vector<infer::SequenceInfo> sequences_by_action() {
  const std::array<const char*, 5> actions = {"stand", "walk", "crouch", "lie", "climb"};
  auto seqs = sequences(40, 100);
  for (std::size_t i = 0; i < seqs.size(); ++i) seqs[i].tags["action"] = actions[i % actions.size()];
  return seqs;
}

// Per action, the fraction of its frames in each split.
std::map<std::string, std::map<Split, double>> fractions_by_action(const std::vector<infer::SequenceInfo>& seqs,
                                                                   const std::map<std::string, Split>& splits) {
  std::map<std::string, std::vector<infer::SequenceInfo>> by_action;
  for (const auto& s : seqs) by_action[s.tags.at("action")].push_back(s);
  std::map<std::string, std::map<Split, double>> out;
  for (const auto& [action, list] : by_action) out[action] = frame_fractions(list, splits);
  return out;
}

TEST(Splits, StratifiedByATagSpreadsEveryValueOverTheSplitsInTheRatios) {
  const auto seqs = sequences_by_action();
  const auto stratified = infer::assign_splits(seqs, {}, 5, {"action"});
  EXPECT_EQ(stratified, infer::assign_splits(seqs, {}, 5, {"action"}));
  // Each action's eight sequences: Train, Validation and Test within one sequence of the ratios
  // (4.5 / 1.3 / 2.2 sequences), so every action is in every split.
  for (auto [action, fractions] : fractions_by_action(seqs, stratified)) {
    EXPECT_NEAR(fractions[Split::kTrain], 0.563, 1.0 / 8) << action;
    EXPECT_NEAR(fractions[Split::kValidation], 0.165, 1.0 / 8) << action;
    EXPECT_NEAR(fractions[Split::kTest], 0.272, 1.0 / 8) << action;
  }
  // The plain deal of the same seed leaves some action out of some split, or far off its share:
  // what stratification is for.
  const auto plain = infer::assign_splits(seqs, {}, 5);
  double worst = 0;
  for (auto [action, fractions] : fractions_by_action(seqs, plain)) worst = std::max(worst, std::abs(fractions[Split::kTest] - 0.272));
  EXPECT_GT(worst, 1.0 / 8);
  // The dataset as a whole stays close to the ratios.
  auto fractions = frame_fractions(seqs, stratified);
  EXPECT_NEAR(fractions[Split::kTrain], 0.563, 0.03);
  EXPECT_NEAR(fractions[Split::kTest], 0.272, 0.03);
}

TEST(Splits, StratifiedGroupsStayWholeAndAStratumOfOneGroupGoesWhereTheDatasetIsShort) {
  auto seqs = sequences_by_action();
  // A group of two sequences with different actions is one unit, in the stratum of its first
  // sequence by name.
  seqs[0].tags["group"] = "pair";
  seqs[1].tags["group"] = "pair";
  // A sequence without the tag is in the stratum of the empty value, alone.
  infer::SequenceInfo untagged{"untagged", 100, {}};
  seqs.push_back(untagged);
  const auto a = infer::assign_splits(seqs, {}, 2, {"action"});
  EXPECT_EQ(a.at("seq_0"), a.at("seq_1"));
  EXPECT_EQ(a.size(), seqs.size());
  // Stratifying by a tag every sequence lacks is one stratum: the plain deal.
  EXPECT_EQ(infer::assign_splits(seqs, {}, 2, {"weather"}), infer::assign_splits(seqs, {}, 2));
  // Stratifying by the sequence's own name: every stratum is one group, dealt by the whole
  // dataset's shares, which is again the plain deal.
  auto named = sequences(30, 100);
  for (auto& s : named) s.tags["id"] = s.name;
  EXPECT_EQ(infer::assign_splits(named, {}, 4, {"id"}), infer::assign_splits(named, {}, 4));
}

TEST(Splits, AStratifyTagNoSequenceCarriesIsRefusedNamingTheTagsTheyCarry) {
  auto seqs = sequences_by_action();
  seqs[3].tags["environment"] = "mine";  // one sequence is enough for a tag to count
  EXPECT_NO_THROW(infer::require_stratify_tags(seqs, {}));
  EXPECT_NO_THROW(infer::require_stratify_tags(seqs, {"action", "environment"}));
  try {
    infer::require_stratify_tags(seqs, {"action", "actoin"});
    FAIL() << "a misspelt tag was accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--stratify: no sequence has the tag 'actoin' (their tags: action, environment)");
  }
  EXPECT_THROW(infer::require_stratify_tags({{"bare", 10, {}}}, {"action"}), UsageError);
}

TEST(PersonMask, NearestNeighbourThroughFiveTwelveSquare) {
  // 640×512 → 512×512 → 128×128 with OpenCV's nearest rule (source = floor(dst · src/dst)):
  // column c of the 128 mask reads column floor(floor(c·4)·1.25) of the label image, row r reads
  // row floor(r·4·1.0).
  LabelImage labels(640, 512);
  labels.at(5, 4) = 3;     // c: floor(4·1.25)=5 → mask column 1; row 4 → mask row 1
  labels.at(6, 4) = 3;     // column 6 is never sampled
  labels.at(639, 511) = 1;  // the last pixel is never sampled either (c=127 → 508 → 635)
  labels.at(635, 508) = 2;
  const auto mask = infer::person_mask_from_labels(labels);
  ASSERT_EQ(mask.size(), 128u * 128u);
  std::size_t people = 0;
  for (auto m : mask) people += m;
  EXPECT_EQ(people, 2u);
  EXPECT_EQ(mask[1 * 128 + 1], 1);
  EXPECT_EQ(mask[127 * 128 + 127], 1);
}

TEST(ValueStatistics, PerFrameStatisticsCombineToTheWholeSet) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 70);
  std::vector<double> all;
  infer::ValueStatistics combined;
  for (int frame = 0; frame < 5; ++frame) {
    std::vector<double> values(1000 + frame * 17);
    for (double& v : values) v = frame == 2 ? 0.0 : u(rng);
    all.insert(all.end(), values.begin(), values.end());
    combined.combine(infer::ValueStatistics::of(values));
  }
  double sum = 0;
  for (double v : all) sum += v;
  const double mean = sum / static_cast<double>(all.size());
  double m2 = 0;
  for (double v : all) m2 += (v - mean) * (v - mean);
  EXPECT_EQ(combined.count, all.size());
  EXPECT_NEAR(combined.mean, mean, 1e-12 * mean);
  EXPECT_NEAR(combined.population_std(), std::sqrt(m2 / static_cast<double>(all.size())), 1e-10);
  EXPECT_EQ(combined.min, 0.0);
  EXPECT_EQ(combined.max, *std::max_element(all.begin(), all.end()));
}

// A small dataset written frame by frame, finalized, checked by NumPy and read back.
TEST(Dataset4d, FinalizedDatasetPassesTheNumPyCheckAndReadsBack) {
  TempDir tmp;
  const fs::path root = tmp / "Dataset4d";
  const infer::Dataset4dPaths paths(root);
  std::vector<infer::SequenceInfo> seqs = {{"b_seq", 3, {{"environment", "mine"}}}, {"a_seq", 2, {{"environment", "forest"}}}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 30);
  for (const auto& s : seqs) {
    for (std::size_t f = 0; f < s.frames; ++f) {
      infer::DatasetFrame frame;
      for (infer::View view : infer::kViews) {
        const auto shape = infer::network_shape(view);
        frame.views[view] = infer::Grid(shape.rows, shape.cols);
        for (double& v : frame.views[view].values) v = (rng() % 50 == 0) ? u(rng) : 0.0;
      }
      std::vector<std::uint8_t> mask(128 * 128, 0);
      for (std::size_t i = 0; i < f * 40; ++i) mask[i * 7 % mask.size()] = 1;
      frame.mask = mask;
      frame.thermal = TemperatureImage(64, 48, 300.0f);
      frame.points = 100 * (f + 1);
      frame.points_in_image = 90 * (f + 1);
      infer::write_dataset_frame(paths, s.name, frame_folder_name(static_cast<int>(f)), frame);
    }
  }
  infer::FinalizeOptions options;
  options.sequences = seqs;
  options.splits = {{"a_seq", Split::kTrain}, {"b_seq", Split::kTest}};
  options.point_stats = {{0.5, 42}, {13, 90}, {-20, 20}, {-84, 40}};
  const infer::DatasetSummary summary = infer::finalize_dataset(paths, options);
  EXPECT_EQ(summary.frames, 5u);
  EXPECT_EQ(summary.points_max, 300u);
  // Points 100, 200 (a_seq) and 100, 200, 300 (b_seq): NumPy's median 200, p95 300 − 0.2·100.
  EXPECT_DOUBLE_EQ(summary.points_p50, 200.0);
  EXPECT_DOUBLE_EQ(summary.points_p95, 280.0);
  EXPECT_DOUBLE_EQ(summary.masks_with_person_fraction, 3.0 / 5.0);

  const CommandResult r = run_command(std::string(RADAR4D_PYTHON) + " " +
                                      quote(fs::path(RADAR4D_SOURCE_DIR) / "tests/infer/dataset/check_dataset4d.py") + " " +
                                      quote(root));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("ok 5 frames"));

  const infer::Dataset4dIndex index = infer::open_dataset4d(tmp.path());
  EXPECT_EQ(index.frames.at("a_seq"), (std::vector<std::string>{"000000", "000001"}));
  EXPECT_EQ(index.splits.at("b_seq"), Split::kTest);
  EXPECT_EQ(index.tags.at("b_seq").at("environment"), "mine");
  EXPECT_EQ(index.point_stats.range_m.max, 42.0);
  const infer::Grid ea = infer::read_view(index, "b_seq", "000002", infer::View::kElevationAzimuth);
  EXPECT_EQ(ea.rows, 128);
  const auto mask = infer::read_mask(index, "b_seq", "000002");
  EXPECT_EQ(std::count(mask.begin(), mask.end(), 1), 80);

  // A listed frame whose file is gone is an error naming the file.
  fs::remove(paths.view_file("a_seq", "000001", infer::View::kRangeAzimuth));
  try {
    (void)infer::open_dataset4d(root);
    ADD_FAILURE() << "a missing view file was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("range_azimuth_processed"));
  }
}

TEST(Dataset4d, FinalizeNamesTheFirstUnfinishedFrame) {
  TempDir tmp;
  const infer::Dataset4dPaths paths(tmp / "Dataset4d");
  infer::FinalizeOptions options;
  options.sequences = {{"only", 1, {}}};
  options.splits = {{"only", Split::kTrain}};
  try {
    (void)infer::finalize_dataset(paths, options);
    ADD_FAILURE() << "finalize accepted a missing frame";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("only/000000"));
  }
}

TEST(Dataset4d, StaleTemporariesAreRemoved) {
  TempDir tmp;
  fs::create_directories(tmp / "a" / "b");
  write_text(tmp / "a" / "b" / ".x.npy.tmp", "partial");
  write_text(tmp / "a" / "keep.npy", "kept");
  infer::remove_stale_temporaries(tmp.path());
  EXPECT_FALSE(fs::exists(tmp / "a" / "b" / ".x.npy.tmp"));
  EXPECT_TRUE(fs::exists(tmp / "a" / "keep.npy"));
}

}  // namespace
}  // namespace radar4d::testing
