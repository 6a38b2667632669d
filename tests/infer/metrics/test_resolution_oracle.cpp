// The EA view's resolution oracle: its cells against the real label pipeline (OpenCV's resizes of
// a label image), its confusion counts against an independent NumPy oracle, and the edge cases.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/label_image.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/dataset/npy.hpp"
#include "infer/metrics/resolution_oracle.hpp"
#include "tests/support/test_support.hpp"

namespace {

using radar4d::infer::ImageSize;
using radar4d::infer::kAzimuthBins;
using radar4d::infer::kElevationBins;
using radar4d::infer::kMaskSize;
using radar4d::infer::ResolutionOracle;
namespace fs = std::filesystem;

constexpr std::size_t kPixels = static_cast<std::size_t>(kMaskSize) * kMaskSize;

// A label image whose person is exactly the thermal pixels the spec bins into raw EA cell (e, a).
radar4d::LabelImage cell_label_image(ImageSize image, int e, int a) {
  radar4d::LabelImage labels(image.width_px, image.height_px);
  for (int v = 0; v < image.height_px; ++v) {
    if (std::nearbyint(v * 27.0 / (image.height_px - 1)) != e) continue;
    for (int u = 0; u < image.width_px; ++u) {
      if (std::nearbyint(u * 43.0 / (image.width_px - 1)) == a) labels.at(u, v) = 7;
    }
  }
  return labels;
}

// Every raw cell, filled in a label image and put through the dataset's own label resizes
// (person_mask_from_labels, OpenCV), is the only cell the oracle sees person in, all of it.
TEST(ResolutionOracle, EachRawCellFilledInTheThermalImageIsThatCellAlone) {
  for (const ImageSize image : {ImageSize{640, 512}, ImageSize{320, 256}}) {
    const ResolutionOracle oracle(image);
    for (int e = 0; e < kElevationBins; ++e) {
      for (int a = 0; a < kAzimuthBins; ++a) {
        const std::vector<std::uint8_t> mask = radar4d::infer::person_mask_from_labels(cell_label_image(image, e, a));
        const radar4d::infer::Grid fraction = oracle.cell_fractions(mask);
        for (int ce = 0; ce < kElevationBins; ++ce) {
          for (int ca = 0; ca < kAzimuthBins; ++ca) {
            ASSERT_EQ(fraction.at(ce, ca), ce == e && ca == a ? 1.0 : 0.0)
                << image.width_px << "x" << image.height_px << " cell " << e << "," << a << " at " << ce << "," << ca;
          }
        }
      }
    }
  }
}

TEST(ResolutionOracle, EmptyAndFullMasks) {
  ResolutionOracle empty, full;
  empty.add(std::vector<std::uint8_t>(kPixels, 0));
  full.add(std::vector<std::uint8_t>(kPixels, 1));
  for (std::size_t t = 0; t < ResolutionOracle::kThresholds.size(); ++t) {
    EXPECT_EQ(empty.matrix(t).at(0, 0), kPixels);
    EXPECT_EQ(empty.matrix(t).at(0, 1), 0u) << "nothing is person";
    EXPECT_EQ(full.matrix(t).at(1, 1), kPixels) << "every fraction is 1";
  }
  EXPECT_EQ(empty.best().person.dice, 0.0);
  EXPECT_EQ(empty.best().threshold, 0.1) << "all thresholds tie: the lowest";
  EXPECT_NEAR(full.best().person.dice, 1.0, 1e-8);
  EXPECT_EQ(full.best().person.iou, 1.0);
}

TEST(ResolutionOracle, BadMasksAndSizesAreRejected) {
  ResolutionOracle oracle;
  EXPECT_THROW(oracle.add(std::vector<std::uint8_t>(kPixels - 1, 0)), std::invalid_argument);
  std::vector<std::uint8_t> three(kPixels, 0);
  three[5] = 2;
  EXPECT_THROW(oracle.add(three), std::invalid_argument);
  EXPECT_THROW(ResolutionOracle(ImageSize{1, 512}), std::invalid_argument);
  EXPECT_THROW(oracle.add(ResolutionOracle(ImageSize{320, 256})), std::invalid_argument);
}

// Random people-like blobs (boxes and ellipses of 1 to 60 pixels, several per mask), empty and
// full masks: the per-threshold confusion counts equal the NumPy oracle's, and so does the best.
TEST(ResolutionOracle, AgreesWithAnIndependentNumPyOracle) {
  radar4d::testing::TempDir tmp;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pos(-10, kMaskSize + 10), size(1, 60), count(0, 4);
  ResolutionOracle oracle, sum_of_halves_a, sum_of_halves_b;
  std::string files;
  constexpr int kMasks = 40;
  for (int m = 0; m < kMasks; ++m) {
    std::vector<std::uint8_t> mask(kPixels, m == 1 ? 1 : 0);
    for (int k = m < 2 ? 0 : count(rng); k > 0; --k) {
      const int r0 = pos(rng), c0 = pos(rng), h = size(rng), w = size(rng) / 3 + 1;
      const bool ellipse = k % 2;
      for (int r = std::max(0, r0); r < std::min(kMaskSize, r0 + h); ++r) {
        for (int c = std::max(0, c0); c < std::min(kMaskSize, c0 + w); ++c) {
          const double y = (r - r0 + 0.5) / h - 0.5, x = (c - c0 + 0.5) / w - 0.5;
          if (!ellipse || x * x + y * y <= 0.25) mask[static_cast<std::size_t>(r) * kMaskSize + c] = 1;
        }
      }
    }
    oracle.add(mask);
    (m % 2 ? sum_of_halves_a : sum_of_halves_b).add(mask);
    // As the dataset stores it: (2, 128, 128) float64 one-hot.
    std::vector<double> one_hot(2 * kPixels);
    for (std::size_t i = 0; i < kPixels; ++i) {
      one_hot[i] = mask[i] ? 0.0 : 1.0;
      one_hot[kPixels + i] = mask[i] ? 1.0 : 0.0;
    }
    const fs::path file = tmp.path() / ("mask" + std::to_string(m) + ".npy");
    radar4d::infer::write_npy(file, {2, kMaskSize, kMaskSize}, one_hot);
    files += " " + radar4d::testing::quote(file);
  }
  sum_of_halves_a.add(sum_of_halves_b);

  const std::string script = std::string(RADAR4D_SOURCE_DIR) + "/tests/infer/metrics/resolution_oracle_peer.py";
  const auto result =
      radar4d::testing::run_command(std::string(RADAR4D_PYTHON) + " " + radar4d::testing::quote(script) + " masks" + files);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json peer = nlohmann::json::parse(result.out);
  ASSERT_EQ(peer.at("thresholds").size(), ResolutionOracle::kThresholds.size());
  std::uint64_t person_predicted_somewhere = 0;
  for (std::size_t t = 0; t < ResolutionOracle::kThresholds.size(); ++t) {
    const nlohmann::json& p = peer.at("thresholds").at(t);
    EXPECT_EQ(p.at("threshold").get<double>(), ResolutionOracle::kThresholds[t]);
    for (const auto& [name, truth, predicted] : {std::tuple{"tp", 1, 1}, {"fp", 0, 1}, {"fn", 1, 0}, {"tn", 0, 0}}) {
      EXPECT_EQ(oracle.matrix(t).at(truth, predicted), p.at(name).get<std::uint64_t>()) << name << " at threshold " << t;
      EXPECT_EQ(sum_of_halves_a.matrix(t).at(truth, predicted), oracle.matrix(t).at(truth, predicted));
    }
    person_predicted_somewhere += oracle.matrix(t).at(0, 1);
  }
  EXPECT_GT(person_predicted_somewhere, 0u) << "the blobs' edges give false positives at low thresholds";
  EXPECT_EQ(oracle.best().threshold, peer.at("best").at("threshold").get<double>());
  EXPECT_NEAR(oracle.best().person.dice, peer.at("best").at("dice").get<double>(), 1e-12);
  EXPECT_NEAR(oracle.best().person.iou, peer.at("best").at("iou").get<double>(), 1e-12);
  EXPECT_GT(oracle.best().person.dice, 0.3);
  EXPECT_LT(oracle.best().person.dice, 0.99) << "cells coarser than the blobs cost some Dice";
}

}  // namespace
