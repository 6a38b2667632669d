// The paper's metrics on a hand-built confusion matrix, against values computed by hand.
#include <gtest/gtest.h>

#include <vector>

#include "infer/metrics/segmentation_metrics.hpp"

namespace radar4d::infer {
namespace {

TEST(ConfusionMatrix, PersonMetricsEqualTheHandComputedValues) {
  // Rows ground truth, columns prediction: 90 background right, 4 background called person,
  // 2 person missed, 6 person found.
  ConfusionMatrix m(2);
  m.add_count(0, 0, 90);
  m.add_count(0, 1, 4);
  m.add_count(1, 0, 2);
  m.add_count(1, 1, 6);
  const ClassMetrics person = m.metrics(1);
  // precision 6 / (6 + 4), recall 6 / (6 + 2), IoU 6 / (8 + 10 − 6), Dice 2PR / (P + R + 1e-8).
  EXPECT_DOUBLE_EQ(person.precision, 0.6);
  EXPECT_DOUBLE_EQ(person.recall, 0.75);
  EXPECT_DOUBLE_EQ(person.iou, 0.5);
  EXPECT_DOUBLE_EQ(person.dice, 2 * 0.6 * 0.75 / (0.6 + 0.75 + 1e-8));
  const ClassMetrics background = m.metrics(0);
  EXPECT_DOUBLE_EQ(background.precision, 90.0 / 92.0);
  EXPECT_DOUBLE_EQ(background.recall, 90.0 / 94.0);
  EXPECT_DOUBLE_EQ(background.iou, 90.0 / 96.0);
  EXPECT_EQ(m.total(), 102u);
}

TEST(ConfusionMatrix, PixelLabelsAccumulateOverFramesAndZeroOverZeroIsZero) {
  ConfusionMatrix m(2);
  const std::vector<std::uint8_t> truth = {0, 0, 1, 1, 0};
  const std::vector<std::uint8_t> predicted = {0, 1, 1, 0, 0};
  m.add(truth, predicted);
  m.add(truth, predicted);
  EXPECT_EQ(m.at(0, 0), 4u);
  EXPECT_EQ(m.at(0, 1), 2u);
  EXPECT_EQ(m.at(1, 0), 2u);
  EXPECT_EQ(m.at(1, 1), 2u);

  // No person anywhere, none predicted: every person metric is 0 / 0, taken as 0.
  ConfusionMatrix empty(2);
  const std::vector<std::uint8_t> background(16, 0);
  empty.add(background, background);
  const ClassMetrics person = empty.metrics(1);
  EXPECT_EQ(person.precision, 0.0);
  EXPECT_EQ(person.recall, 0.0);
  EXPECT_EQ(person.iou, 0.0);
  EXPECT_EQ(person.dice, 0.0);
  EXPECT_DOUBLE_EQ(empty.metrics(0).dice, 2.0 / (2.0 + 1e-8));

  ConfusionMatrix sum(2);
  sum.add(m);
  sum.add(empty);
  EXPECT_EQ(sum.total(), m.total() + empty.total());
  EXPECT_THROW(m.add(truth, background), std::invalid_argument);
  const std::vector<std::uint8_t> bad = {0, 0, 2, 1, 0};
  EXPECT_THROW(m.add(bad, predicted), std::invalid_argument);
}

}  // namespace
}  // namespace radar4d::infer
