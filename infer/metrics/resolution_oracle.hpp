// The EA view's resolution oracle: how well a perfect detector segments people when it knows
// only as much as the raw EA grid (28 × 44 cells) can hold, the yardstick for a model's Dice.
//
// The oracle is told, for every raw EA cell, which fraction of the mask pixels in that cell are
// person. A mask pixel lies in the cell of the thermal pixel (u, v) it was taken from (the
// label's nearest-neighbour resizes, W × H → 512 × 512 → 128 × 128, take pixel (floor(floor(4c) ·
// W / 512), floor(floor(4r) · H / 512)) for mask pixel (r, c)), binned as the spec bins a radar
// point: a = round(u · 43 / (W − 1)), e = round(v · 27 / (H − 1)). It upsamples the fractions to
// 128 × 128 exactly as the heatmaps are upsampled (resize_linear: bilinear, OpenCV's pixel
// centres) and marks person where the result reaches a threshold.
//
// No radar knows that much (its points sample the cells, with clutter and noise), and no network
// gets finer than the cells except by guessing shapes, so the oracle's person Dice is about the
// most this representation allows on a split; for small and far people it is low. It is taken
// at the best of a fixed set of thresholds, per split or tag value: an oracle may choose.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "infer/heatmap/heatmaps.hpp"
#include "infer/metrics/segmentation_metrics.hpp"

namespace radar4d::infer {

class ResolutionOracle {
 public:
  // Fractions at or above the threshold are marked person.
  static constexpr std::array<double, 9> kThresholds = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};

  // `thermal`: the size of the images the masks were made from (the spec's 640 × 512).
  // std::invalid_argument for an image smaller than 2 × 2.
  explicit ResolutionOracle(ImageSize thermal = {});

  // One mask: 128 × 128 labels (0 background, 1 person), row-major. std::invalid_argument for
  // another length or another label.
  void add(std::span<const std::uint8_t> truth);
  // Another oracle's masks (per-sequence accumulation); std::invalid_argument for another image size.
  void add(const ResolutionOracle& other);

  // One mask's person fraction of each raw EA cell (28 × 44; 0 for a cell no mask pixel lies in),
  // and those upsampled to 128 × 128, what the thresholds apply to. The same errors as add().
  Grid cell_fractions(std::span<const std::uint8_t> truth) const;
  Grid upsampled_fractions(std::span<const std::uint8_t> truth) const;
  // The confusion matrix at kThresholds[index].
  const ConfusionMatrix& matrix(std::size_t index) const { return matrices_.at(index); }

  struct Best {
    double threshold = 0;
    ClassMetrics person;
  };
  // The threshold with the highest person Dice (the lowest of equal ones), and its metrics.
  Best best() const;

 private:
  struct Geometry;  // which raw cell each mask pixel lies in, and each cell's pixel count
  std::shared_ptr<const Geometry> geometry_;  // shared by copies (one oracle per sequence)
  std::array<ConfusionMatrix, kThresholds.size()> matrices_;
};

// {"threshold": t, "person": {"dice", "iou", "precision", "recall"}}
nlohmann::json to_json(const ResolutionOracle::Best& best);

}  // namespace radar4d::infer
