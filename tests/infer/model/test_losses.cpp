// The losses on small hand-built inputs, against the spec's formulas evaluated by hand here.
#include <gtest/gtest.h>

#include <cmath>

#include "infer/model/losses.hpp"

namespace radar4d::infer {
namespace {

// One sample, two classes, a 1 × 2 image: pixel 0 logits (0, ln 3) → p = (1/4, 3/4), target
// person; pixel 1 logits (ln 4, 0) → p = (4/5, 1/5), target background.
struct Tiny {
  torch::Tensor logits = torch::tensor({0.0, std::log(4.0), std::log(3.0), 0.0}, torch::kFloat64).reshape({1, 2, 1, 2});
  torch::Tensor target = torch::tensor({1, 0}, torch::kLong).reshape({1, 1, 2});
  torch::Tensor weights = torch::tensor({0.1, 0.9}, torch::kFloat64);
};

TEST(Losses, WeightedCrossEntropyIsTheWeightedMean) {
  const Tiny t;
  // (0.9 · −log(3/4) + 0.1 · −log(4/5)) / (0.9 + 0.1)
  const double expected = (0.9 * -std::log(0.75) + 0.1 * -std::log(0.8)) / 1.0;
  EXPECT_NEAR(weighted_cross_entropy(t.logits, t.target, t.weights).item<double>(), expected, 1e-12);
}

TEST(Losses, SoftDiceFollowsTheSpecFormula) {
  const Tiny t;
  const double e = 1e-6;
  // p per (class, pixel): bg (1/4, 4/5), person (3/4, 1/5); t = one-hot + e: bg (e, 1 + e),
  // person (1 + e, e).
  const double p[2][2] = {{0.25, 0.8}, {0.75, 0.2}};
  const double q[2][2] = {{e, 1 + e}, {1 + e, e}};
  double intersection = 0, sum = 0;
  for (int c = 0; c < 2; ++c) {
    for (int i = 0; i < 2; ++i) {
      intersection += p[c][i] * q[c][i];
      sum += p[c][i] * p[c][i] + q[c][i] * q[c][i];
    }
  }
  const double dice = 2 * intersection / (sum + e);
  EXPECT_NEAR(soft_dice(t.logits, t.target).item<double>(), 1 - dice, 1e-12);
  EXPECT_NEAR(segmentation_loss(LossKind::kSdice, t.logits, t.target, t.weights).item<double>(), 10 * (1 - dice), 1e-11);
  const double wce = (0.9 * -std::log(0.75) + 0.1 * -std::log(0.8));
  EXPECT_NEAR(segmentation_loss(LossKind::kWceW10Sdice, t.logits, t.target, t.weights).item<double>(),
              0.5 * wce + 5 * (1 - dice), 1e-11);
}

TEST(Losses, BatchMeanOfSoftDiceAndNames) {
  const Tiny t;
  // Two samples: the tiny one and a perfect one (very confident and right) average.
  const torch::Tensor confident = torch::tensor({50.0, -50.0, -50.0, 50.0}, torch::kFloat64).reshape({1, 2, 1, 2});
  const torch::Tensor target2 = torch::tensor({0, 1}, torch::kLong).reshape({1, 1, 2});
  const double one = soft_dice(t.logits, t.target).item<double>();
  const double two = soft_dice(confident, target2).item<double>();
  EXPECT_LT(two, 1e-5);
  EXPECT_NEAR(soft_dice(torch::cat({t.logits, confident}), torch::cat({t.target, target2})).item<double>(), 0.5 * (one + two),
              1e-12);
  EXPECT_EQ(loss_from_string("wce_w10sdice"), LossKind::kWceW10Sdice);
  EXPECT_EQ(to_string(LossKind::kSdice), "sdice");
  EXPECT_FALSE(loss_from_string("dice").has_value());
  EXPECT_THROW(soft_dice(t.logits, torch::zeros({1, 2}, torch::kLong)), std::invalid_argument);
}

}  // namespace
}  // namespace radar4d::infer
