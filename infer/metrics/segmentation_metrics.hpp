// The paper's segmentation metrics as the public code computes them (shared/spec/tmva4d.md,
// "Metrics"): one confusion matrix, rows ground truth and columns prediction, accumulated over
// every frame of a split; then per class precision = diag / column sum, recall = diag / row sum,
// IoU = diag / (row + column − diag), Dice = 2PR / (P + R + 1e-8), each NaN (0 / 0) taken as 0.
// Plain C++: evaluation of saved predictions needs no network.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace radar4d::infer {

struct ClassMetrics {
  double precision = 0;
  double recall = 0;
  double iou = 0;
  double dice = 0;
};

class ConfusionMatrix {
 public:
  explicit ConfusionMatrix(int classes = 2);

  int classes() const { return classes_; }
  // Adds one frame (or batch): labels per pixel, ground truth and prediction of equal length.
  // std::invalid_argument for differing lengths or a label outside [0, classes).
  void add(std::span<const std::uint8_t> truth, std::span<const std::uint8_t> prediction);
  // Adds another matrix of the same size (per-shard or per-tag accumulation).
  void add(const ConfusionMatrix& other);
  void add_count(int truth, int prediction, std::uint64_t count);

  std::uint64_t at(int truth, int prediction) const {
    return counts_[static_cast<std::size_t>(truth) * static_cast<std::size_t>(classes_) + static_cast<std::size_t>(prediction)];
  }
  std::uint64_t total() const;

  ClassMetrics metrics(int label) const;

 private:
  int classes_;
  std::vector<std::uint64_t> counts_;  // row-major, truth × prediction
};

// {"dice", "iou", "precision", "recall"}
nlohmann::json to_json(const ClassMetrics& metrics);
// {"person": {...}, "background": {...}, "frames": frames}: metrics.json's entry (spec README).
nlohmann::json metrics_json(const ConfusionMatrix& matrix, std::size_t frames);

}  // namespace radar4d::infer
