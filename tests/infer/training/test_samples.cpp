// Samples as the networks see them (infer/training/samples.hpp), on hand-made data: which frames
// make a sample, oldest first; the min-max normalisation without clipping; the physical and
// reference flips on tiny arrays; the flip and batch-order draws; batches that never mix
// sequences.
#include <gtest/gtest.h>

#include <set>

#include "core/error.hpp"
#include "core/frame_naming.hpp"
#include "infer/dataset/npy.hpp"
#include "infer/training/samples.hpp"
#include "tests/support/test_support.hpp"

namespace radar4d::infer {
namespace {

using testing::TempDir;

std::string frame_name(int f) { return frame_folder_name(f); }

// A dataset index over sequences of the given lengths and splits (no files).
Dataset4dIndex index_of(const std::vector<std::tuple<std::string, int, Split>>& sequences) {
  Dataset4dIndex index;
  for (const auto& [name, frames, split] : sequences) {
    index.splits[name] = split;
    for (int f = 0; f < frames; ++f) index.frames[name].push_back(frame_name(f));
  }
  return index;
}

TEST(Samples, AFrameIsASampleOnlyWithItsTMinusOnePredecessors) {
  const Dataset4dIndex index = index_of({{"a", 5, Split::kTrain}, {"b", 2, Split::kTrain}, {"c", 3, Split::kTest}});
  const std::vector<SampleRef> three = list_samples(index, {"b", "a", "c"}, 3);
  const std::vector<SampleRef> expected = {{"a", 2}, {"a", 3}, {"a", 4}, {"c", 2}};
  EXPECT_EQ(three, expected) << "b is too short for T = 3; sequences keep the order given";
  EXPECT_EQ(list_samples(index, {"b"}, 1), (std::vector<SampleRef>{{"b", 0}, {"b", 1}}));
  EXPECT_TRUE(list_samples(index, {"a"}, 6).empty());
  EXPECT_THROW(list_samples(index, {"a"}, 0), std::invalid_argument);
}

TEST(Samples, SplitSelectorsNameSequencesOrFail) {
  const Dataset4dIndex index = index_of({{"a", 5, Split::kTrain}, {"b", 2, Split::kTrain}, {"c", 3, Split::kTest}});
  EXPECT_EQ(sequences_of_split(index, "Train"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(sequences_of_split(index, "all"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(sequences_of_split(index, "Validation").empty());
  EXPECT_THROW(sequences_of_split(index, "test"), UsageError);
  EXPECT_THROW(split_samples(index, "Validation", 1), UsageError) << "a split without sequences";
  EXPECT_THROW(split_samples(index, "Test", 4), InputError) << "sequences too short for T";
  EXPECT_EQ(split_samples(index, "Test", 3).size(), 1u);
}

// A dataset on disk whose view value at pixel i of frame f is 10·f + (i mod 7) + view offset, and
// whose mask marks pixel f of the first row as person.
class SampleFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    index_ = index_of({{"seq", 4, Split::kTrain}});
    index_.root = tmp_.path();
    const Dataset4dPaths paths(index_.root);
    for (int f = 0; f < 4; ++f) {
      for (View view : kViews) {
        const GridShape shape = network_shape(view);
        std::vector<double> values(static_cast<std::size_t>(shape.rows) * shape.cols);
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = value(f, i, view);
        const auto file = paths.view_file("seq", frame_name(f), view);
        std::filesystem::create_directories(file.parent_path());
        write_npy(file, {static_cast<std::size_t>(shape.rows), static_cast<std::size_t>(shape.cols)}, values);
      }
      std::vector<double> one_hot(2 * 128 * 128, 0.0);
      for (std::size_t i = 0; i < 128 * 128; ++i) one_hot[i] = 1.0;
      one_hot[static_cast<std::size_t>(f)] = 0.0;
      one_hot[128 * 128 + static_cast<std::size_t>(f)] = 1.0;
      const auto file = paths.annotation_file("seq", frame_name(f));
      std::filesystem::create_directories(file.parent_path());
      write_npy(file, {2, 128, 128}, one_hot);
    }
  }
  static double value(int frame, std::size_t pixel, View view) {
    return 10.0 * frame + static_cast<double>(pixel % 7) + static_cast<double>(view);
  }

  TempDir tmp_;
  Dataset4dIndex index_;
};

TEST_F(SampleFiles, ViewsAreStackedOldestFirstAndNormalisedWithoutClipping) {
  ViewNormalisation normalisation;
  for (View view : kViews) normalisation.by_view[static_cast<std::size_t>(view)] = {2.0, 22.0};
  const std::vector<SampleRef> samples = {{"seq", 2}, {"seq", 3}};
  const SampleBatch batch = load_batch(index_, samples, 3, normalisation, /*with_masks=*/true);
  ASSERT_EQ(batch.size(), 2u);
  for (View view : kViews) {
    const std::size_t v = static_cast<std::size_t>(view);
    const GridShape shape = network_shape(view);
    EXPECT_EQ(batch.shapes[v], shape);
    const std::size_t plane = static_cast<std::size_t>(shape.rows) * shape.cols;
    ASSERT_EQ(batch.views[v].size(), 2 * 3 * plane);
    for (std::size_t b = 0; b < 2; ++b) {
      for (std::size_t t = 0; t < 3; ++t) {
        const int frame = static_cast<int>(samples[b].last_frame) - 2 + static_cast<int>(t);
        for (std::size_t i : {std::size_t{0}, std::size_t{5}, plane - 1}) {
          const float expected = static_cast<float>((value(frame, i, view) - 2.0) / 20.0);
          EXPECT_EQ(batch.views[v][(b * 3 + t) * plane + i], expected) << short_name(view) << " b " << b << " t " << t;
        }
      }
    }
  }
  // Frame 3 of the EA view reaches 30 + 6 + 0 = 36 > max_val: (36 − 2) / 20 = 1.7, not clipped.
  EXPECT_FLOAT_EQ(batch.views[0][(1 * 3 + 2) * 128 * 128 + 6], 1.7f);
  // The masks are the last frame's.
  ASSERT_EQ(batch.masks.size(), 2u * 128 * 128);
  EXPECT_EQ(batch.masks[2], 1);
  EXPECT_EQ(batch.masks[3], 0);
  EXPECT_EQ(batch.masks[128 * 128 + 3], 1);
  EXPECT_EQ(batch.masks[128 * 128 + 2], 0);
  EXPECT_TRUE(load_batch(index_, samples, 3, normalisation, /*with_masks=*/false).masks.empty());
}

TEST_F(SampleFiles, AMissingViewFileIsAnInputErrorNamingIt) {
  const auto file = Dataset4dPaths(index_.root).view_file("seq", frame_name(1), View::kElevationDoppler);
  std::filesystem::remove(file);
  const std::vector<SampleRef> samples = {{"seq", 2}};
  try {
    load_batch(index_, samples, 3, ViewNormalisation{}, false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
  }
}

TEST(Normalisation, FormulaJsonAndAnEmptyView) {
  EXPECT_FLOAT_EQ(normalised(5.0, {1.0, 9.0}), 0.5f);
  EXPECT_FLOAT_EQ(normalised(-1.0, {1.0, 9.0}), -0.25f) << "no clipping below";
  EXPECT_EQ(normalised(0.0, {0.0, 0.0}), 0.0f) << "a view that never left 0 stays 0 instead of NaN";
  ViewNormalisation n;
  for (View view : kViews) n.by_view[static_cast<std::size_t>(view)] = {static_cast<double>(view), 60.0 + static_cast<double>(view)};
  const nlohmann::json j = to_json(n);
  EXPECT_EQ(j.at("ra").at("max_val").get<double>(), 63.0);
  const ViewNormalisation back = normalisation_from_json(j, "x.ckpt");
  for (std::size_t v = 0; v < 5; ++v) EXPECT_EQ(back.by_view[v], n.by_view[v]);
  nlohmann::json broken = j;
  broken["ed"].erase("min_val");
  EXPECT_THROW(normalisation_from_json(broken, "x.ckpt"), InputError);
}

// One sample of 2 × 3 planes, T = 2, each view holding 0 … 11 plus 100·view, and a 2 × 3 mask.
SampleBatch tiny_batch(std::size_t samples = 1) {
  SampleBatch batch;
  batch.frames = 2;
  for (std::size_t b = 0; b < samples; ++b) batch.samples.push_back({"s", b + 1});
  for (View view : kViews) {
    const std::size_t v = static_cast<std::size_t>(view);
    batch.shapes[v] = {2, 3};
    for (std::size_t i = 0; i < samples * 12; ++i) batch.views[v].push_back(static_cast<float>(100 * v + i % 12));
  }
  batch.mask_shape = {2, 3};
  for (std::size_t i = 0; i < samples * 6; ++i) batch.masks.push_back(static_cast<std::uint8_t>(i % 6));
  return batch;
}

// 0 … 11 as two 2 × 3 planes, mirrored as asked.
std::vector<float> planes(bool columns, bool rows, float offset) {
  std::vector<float> out;
  for (int t = 0; t < 2; ++t) {
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 3; ++c) {
        const int rr = rows ? 1 - r : r, cc = columns ? 2 - c : c;
        out.push_back(offset + static_cast<float>(t * 6 + rr * 3 + cc));
      }
    }
  }
  return out;
}

std::vector<std::uint8_t> mask(bool columns, bool rows) {
  std::vector<std::uint8_t> out;
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) out.push_back(static_cast<std::uint8_t>((rows ? 1 - r : r) * 3 + (columns ? 2 - c : c)));
  }
  return out;
}

std::vector<float> view_of(const SampleBatch& batch, View view) { return batch.views[static_cast<std::size_t>(view)]; }
float offset(View view) { return 100.0f * static_cast<float>(view); }

TEST(Flips, PhysicalAzimuthFlipMirrorsTheAzimuthAxisOfEaRaDaAndTheMaskColumns) {
  SampleBatch batch = tiny_batch();
  apply_flips(batch, 0, FlipMode::kPhysical, {true, false});
  for (View view : {View::kElevationAzimuth, View::kRangeAzimuth, View::kDopplerAzimuth}) {
    EXPECT_EQ(view_of(batch, view), planes(true, false, offset(view))) << short_name(view);
  }
  for (View view : {View::kElevationRange, View::kElevationDoppler}) {
    EXPECT_EQ(view_of(batch, view), planes(false, false, offset(view))) << short_name(view) << " has no azimuth axis";
  }
  EXPECT_EQ(batch.masks, mask(true, false));
}

TEST(Flips, PhysicalElevationFlipMirrorsTheElevationAxisOfEaErEdAndTheMaskRows) {
  SampleBatch batch = tiny_batch();
  apply_flips(batch, 0, FlipMode::kPhysical, {false, true});
  for (View view : {View::kElevationAzimuth, View::kElevationRange, View::kElevationDoppler}) {
    EXPECT_EQ(view_of(batch, view), planes(false, true, offset(view))) << short_name(view);
  }
  for (View view : {View::kRangeAzimuth, View::kDopplerAzimuth}) {
    EXPECT_EQ(view_of(batch, view), planes(false, false, offset(view))) << short_name(view) << " has no elevation axis";
  }
  EXPECT_EQ(batch.masks, mask(false, true));
}

TEST(Flips, ReferenceFlipsMirrorRowsAndColumnsOfEveryViewAlike) {
  for (const SampleFlips flips : {SampleFlips{true, false}, SampleFlips{false, true}, SampleFlips{true, true}}) {
    SampleBatch batch = tiny_batch();
    apply_flips(batch, 0, FlipMode::kReference, flips);
    for (View view : kViews) {
      EXPECT_EQ(view_of(batch, view), planes(flips.horizontal, flips.vertical, offset(view))) << short_name(view);
    }
    EXPECT_EQ(batch.masks, mask(flips.horizontal, flips.vertical));
  }
}

TEST(Flips, OnlyTheNamedSampleChangesAndNoneChangesNothing) {
  SampleBatch batch = tiny_batch(2);
  const SampleBatch before = batch;
  apply_flips(batch, 1, FlipMode::kNone, {true, true});
  EXPECT_EQ(batch.views, before.views);
  apply_flips(batch, 1, FlipMode::kReference, {true, true});
  for (View view : kViews) {
    const std::vector<float> v = view_of(batch, view);
    EXPECT_EQ(std::vector<float>(v.begin(), v.begin() + 12), planes(false, false, offset(view)));
    EXPECT_EQ(std::vector<float>(v.begin() + 12, v.end()), planes(true, true, offset(view)));
  }
  EXPECT_THROW(apply_flips(batch, 2, FlipMode::kReference, {true, true}), std::out_of_range);
}

TEST(Flips, DrawsAreFairIndependentAndAPureFunctionOfSeedEpochAndSample) {
  int horizontal = 0, vertical = 0, both = 0;
  constexpr int kSamples = 4000;
  for (int i = 0; i < kSamples; ++i) {
    const SampleFlips f = draw_flips(FlipMode::kPhysical, 7, 3, static_cast<std::uint64_t>(i));
    EXPECT_EQ(f, draw_flips(FlipMode::kReference, 7, 3, static_cast<std::uint64_t>(i)));
    horizontal += f.horizontal;
    vertical += f.vertical;
    both += f.horizontal && f.vertical;
    EXPECT_EQ(draw_flips(FlipMode::kNone, 7, 3, static_cast<std::uint64_t>(i)), SampleFlips{});
  }
  EXPECT_NEAR(horizontal / static_cast<double>(kSamples), 0.5, 0.04);
  EXPECT_NEAR(vertical / static_cast<double>(kSamples), 0.5, 0.04);
  EXPECT_NEAR(both / static_cast<double>(kSamples), 0.25, 0.04);
  int differ = 0;
  for (int i = 0; i < 64; ++i) differ += draw_flips(FlipMode::kPhysical, 7, 4, i) != draw_flips(FlipMode::kPhysical, 7, 3, i);
  EXPECT_GT(differ, 10) << "another epoch draws other flips";
}

TEST(Batches, NeverMixSequencesAndCoverEverySampleOnce) {
  const Dataset4dIndex index = index_of({{"a", 9, Split::kTrain}, {"b", 5, Split::kTrain}, {"c", 1, Split::kTrain}});
  const std::vector<SampleRef> samples = list_samples(index, {"a", "b", "c"}, 3);  // a: 7, b: 3, c: none
  const std::vector<BatchRange> batches = make_batches(samples, 4);
  const std::vector<BatchRange> expected = {{0, 4}, {4, 7}, {7, 10}};
  EXPECT_EQ(batches, expected);
  for (const BatchRange& r : batches) {
    for (std::size_t i = r.begin; i < r.end; ++i) EXPECT_EQ(samples[i].sequence, samples[r.begin].sequence);
  }
  EXPECT_EQ(make_batches(samples, 1).size(), samples.size());
  EXPECT_EQ(make_batches(samples, 100).size(), 2u) << "one batch per sequence";
  EXPECT_THROW(make_batches(samples, 0), std::invalid_argument);
}

TEST(Batches, TheOrderIsASeededPermutationThatChangesWithTheEpoch) {
  const std::vector<std::size_t> order = batch_order(10, 1, 0);
  EXPECT_EQ(std::set<std::size_t>(order.begin(), order.end()).size(), 10u);
  EXPECT_EQ(*std::max_element(order.begin(), order.end()), 9u);
  EXPECT_EQ(order, batch_order(10, 1, 0));
  EXPECT_NE(order, batch_order(10, 1, 1));
  EXPECT_NE(order, batch_order(10, 2, 0));
  EXPECT_TRUE(batch_order(0, 1, 0).empty());
  EXPECT_EQ(batch_order(1, 1, 5), std::vector<std::size_t>{0});
}

}  // namespace
}  // namespace radar4d::infer
