// The person decision threshold: the sweep's per-threshold confusion matrices against masks made
// pixel by pixel, the float32 edge of the rule, and the choice of the best threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "infer/metrics/decision_threshold.hpp"

namespace radar4d::infer {
namespace {

TEST(DecisionThreshold, TheGridIsTwentiethsFromOneToNineteen) {
  const std::vector<double>& grid = person_threshold_grid();
  ASSERT_EQ(grid.size(), 19u);
  EXPECT_DOUBLE_EQ(grid.front(), 0.05);
  EXPECT_DOUBLE_EQ(grid[9], 0.5);
  EXPECT_DOUBLE_EQ(grid.back(), 0.95);
  EXPECT_TRUE(is_person_threshold(0.9));
  EXPECT_FALSE(is_person_threshold(0.0));
  EXPECT_FALSE(is_person_threshold(1.0));
  EXPECT_FALSE(is_person_threshold(std::nan("")));
}

TEST(DecisionThreshold, PersonIsAProbabilityAboveTheFloat32Threshold) {
  const float at = 0.9f;  // float32(0.9), below 0.9
  const std::vector<float> probabilities = {at, std::nextafter(at, 1.0f), std::nextafter(at, 0.0f), 1.0f, 0.0f};
  EXPECT_EQ(person_mask_at(probabilities, 0.9), (std::vector<std::uint8_t>{0, 1, 0, 1, 0}));
}

TEST(DecisionThreshold, EachThresholdsMatrixEqualsTheMaskItMakesPixelByPixel) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  ThresholdSweep sweep, first_half, second_half;
  std::vector<std::vector<std::uint8_t>> truths;
  std::vector<std::vector<float>> probabilities;
  for (int frame = 0; frame < 6; ++frame) {
    std::vector<std::uint8_t> truth(500);
    std::vector<float> p(500);
    for (std::size_t i = 0; i < p.size(); ++i) {
      truth[i] = uniform(rng) < 0.3f ? 1 : 0;
      // Person pixels lean high; some values sit exactly on the grid's float32 thresholds.
      p[i] = i % 25 == 0 ? static_cast<float>(person_threshold_grid()[i % 19]) : (truth[i] ? std::sqrt(uniform(rng)) : uniform(rng) * uniform(rng));
    }
    sweep.add(truth, p);
    (frame < 3 ? first_half : second_half).add(truth, p);
    truths.push_back(truth);
    probabilities.push_back(p);
  }
  ThresholdSweep merged = first_half;
  merged.add(second_half);
  for (std::size_t j = 0; j < person_threshold_grid().size(); ++j) {
    ConfusionMatrix expected(2);
    for (std::size_t f = 0; f < truths.size(); ++f) expected.add(truths[f], person_mask_at(probabilities[f], person_threshold_grid()[j]));
    for (int t = 0; t < 2; ++t) {
      for (int p = 0; p < 2; ++p) {
        EXPECT_EQ(sweep.matrix(j).at(t, p), expected.at(t, p)) << "threshold " << person_threshold_grid()[j];
        EXPECT_EQ(merged.matrix(j).at(t, p), expected.at(t, p));
      }
    }
  }
}

TEST(DecisionThreshold, BestIsTheHighestDiceAndTiesGoNearestOneHalf) {
  // Person pixels at 0.72 and 0.81, background at 0.62 and 0.31: every threshold in [0.65, 0.70]
  // separates them (Dice 1); the one nearest 0.5 of those is 0.65.
  const std::vector<std::uint8_t> truth = {1, 1, 0, 0};
  const std::vector<float> probabilities = {0.72f, 0.81f, 0.62f, 0.31f};
  ThresholdSweep sweep;
  sweep.add(truth, probabilities);
  const ThresholdSweep::Choice best = sweep.best();
  EXPECT_DOUBLE_EQ(best.threshold, 0.65);
  EXPECT_NEAR(best.person.dice, 1.0, 1e-8);
  // At 0.5 one background pixel is marked: precision 2/3, recall 1.
  const ClassMetrics at_half = sweep.matrix(9).metrics(1);
  EXPECT_DOUBLE_EQ(at_half.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(at_half.recall, 1.0);
  // Nobody in the frames: every Dice is 0, and the choice is 0.5 itself.
  ThresholdSweep empty;
  empty.add(std::vector<std::uint8_t>{0, 0}, std::vector<float>{0.2f, 0.7f});
  EXPECT_DOUBLE_EQ(empty.best().threshold, 0.5);
  const nlohmann::json rows = to_json(sweep);
  ASSERT_EQ(rows.size(), 19u);
  EXPECT_DOUBLE_EQ(rows[12]["threshold"].get<double>(), 0.65);
  EXPECT_NEAR(rows[12]["person"]["dice"].get<double>(), 1.0, 1e-8);
}

TEST(DecisionThreshold, BadInputThrows) {
  ThresholdSweep sweep;
  EXPECT_THROW(sweep.add(std::vector<std::uint8_t>{0, 1}, std::vector<float>{0.5f}), std::invalid_argument);
  EXPECT_THROW(sweep.add(std::vector<std::uint8_t>{2}, std::vector<float>{0.5f}), std::invalid_argument);
  EXPECT_THROW(sweep.matrix(19), std::out_of_range);
}

}  // namespace
}  // namespace radar4d::infer
