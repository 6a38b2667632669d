#include "infer/metrics/segmentation_metrics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace radar4d::infer {
namespace {

// a / b with the public code's rule: NaN (0 / 0) becomes 0.
double ratio_or_zero(double a, double b) {
  const double r = a / b;
  return std::isnan(r) ? 0.0 : r;
}

}  // namespace

ConfusionMatrix::ConfusionMatrix(int classes) : classes_(classes) {
  if (classes < 1) throw std::invalid_argument("ConfusionMatrix: needs at least one class");
  counts_.assign(static_cast<std::size_t>(classes) * static_cast<std::size_t>(classes), 0);
}

void ConfusionMatrix::add(std::span<const std::uint8_t> truth, std::span<const std::uint8_t> prediction) {
  if (truth.size() != prediction.size()) {
    throw std::invalid_argument("ConfusionMatrix: " + std::to_string(truth.size()) + " truth labels, " +
                                std::to_string(prediction.size()) + " predicted");
  }
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] >= classes_ || prediction[i] >= classes_) {
      throw std::invalid_argument("ConfusionMatrix: label outside [0, " + std::to_string(classes_) + ")");
    }
    ++counts_[static_cast<std::size_t>(truth[i]) * static_cast<std::size_t>(classes_) + prediction[i]];
  }
}

void ConfusionMatrix::add(const ConfusionMatrix& other) {
  if (other.classes_ != classes_) throw std::invalid_argument("ConfusionMatrix: class counts differ");
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
}

void ConfusionMatrix::add_count(int truth, int prediction, std::uint64_t count) {
  if (truth < 0 || truth >= classes_ || prediction < 0 || prediction >= classes_) {
    throw std::invalid_argument("ConfusionMatrix: label outside [0, " + std::to_string(classes_) + ")");
  }
  counts_[static_cast<std::size_t>(truth) * static_cast<std::size_t>(classes_) + static_cast<std::size_t>(prediction)] += count;
}

std::uint64_t ConfusionMatrix::total() const {
  std::uint64_t n = 0;
  for (std::uint64_t c : counts_) n += c;
  return n;
}

ClassMetrics ConfusionMatrix::metrics(int label) const {
  if (label < 0 || label >= classes_) throw std::invalid_argument("ConfusionMatrix::metrics: no such class");
  double row = 0, column = 0;
  for (int k = 0; k < classes_; ++k) {
    row += static_cast<double>(at(label, k));
    column += static_cast<double>(at(k, label));
  }
  const double diag = static_cast<double>(at(label, label));
  ClassMetrics m;
  m.precision = ratio_or_zero(diag, column);
  m.recall = ratio_or_zero(diag, row);
  m.iou = ratio_or_zero(diag, row + column - diag);
  m.dice = ratio_or_zero(2.0 * m.precision * m.recall, m.precision + m.recall + 1e-8);
  return m;
}

nlohmann::json to_json(const ClassMetrics& m) {
  return {{"dice", m.dice}, {"iou", m.iou}, {"precision", m.precision}, {"recall", m.recall}};
}

nlohmann::json metrics_json(const ConfusionMatrix& matrix, std::size_t frames) {
  return {{"person", to_json(matrix.metrics(1))}, {"background", to_json(matrix.metrics(0))}, {"frames", frames}};
}

}  // namespace radar4d::infer
