#include "infer/metrics/decision_threshold.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"

namespace radar4d::infer {

const std::vector<double>& person_threshold_grid() {
  static const std::vector<double> grid = [] {
    std::vector<double> values;
    for (int k = 1; k <= 19; ++k) values.push_back(k / 20.0);
    return values;
  }();
  return grid;
}

bool is_person_threshold(double threshold) { return std::isfinite(threshold) && threshold > 0.0 && threshold < 1.0; }

std::vector<std::uint8_t> person_mask_at(std::span<const float> person_probability, double threshold) {
  const float limit = static_cast<float>(threshold);
  std::vector<std::uint8_t> mask(person_probability.size());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = person_probability[i] > limit ? 1 : 0;
  return mask;
}

ThresholdSweep::ThresholdSweep() {
  for (auto& counts : pixels_) counts.assign(person_threshold_grid().size() + 1, 0);
}

void ThresholdSweep::add(std::span<const std::uint8_t> truth, std::span<const float> person_probability) {
  if (truth.size() != person_probability.size()) {
    throw std::invalid_argument("ThresholdSweep::add: " + std::to_string(truth.size()) + " labels for " +
                                std::to_string(person_probability.size()) + " probabilities");
  }
  std::vector<float> limits;
  for (double t : person_threshold_grid()) limits.push_back(static_cast<float>(t));
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] > 1) throw std::invalid_argument("ThresholdSweep::add: label " + std::to_string(truth[i]) + " is not 0 or 1");
    // How many thresholds the probability exceeds: the grid is ascending.
    const auto exceeded = std::lower_bound(limits.begin(), limits.end(), person_probability[i]) - limits.begin();
    ++pixels_[truth[i]][static_cast<std::size_t>(exceeded)];
  }
}

void ThresholdSweep::add(const ThresholdSweep& other) {
  for (int label = 0; label < 2; ++label) {
    for (std::size_t k = 0; k < pixels_[label].size(); ++k) pixels_[label][k] += other.pixels_[label][k];
  }
}

ConfusionMatrix ThresholdSweep::matrix(std::size_t index) const {
  if (index >= person_threshold_grid().size()) throw std::out_of_range("ThresholdSweep::matrix: no threshold " + std::to_string(index));
  ConfusionMatrix matrix(2);
  for (int label = 0; label < 2; ++label) {
    std::uint64_t person = 0, background = 0;
    for (std::size_t k = 0; k < pixels_[label].size(); ++k) (k > index ? person : background) += pixels_[label][k];
    matrix.add_count(label, 1, person);
    matrix.add_count(label, 0, background);
  }
  return matrix;
}

ThresholdSweep::Choice ThresholdSweep::best() const {
  const std::vector<double>& grid = person_threshold_grid();
  Choice choice;
  bool found = false;
  for (std::size_t j = 0; j < grid.size(); ++j) {
    const ClassMetrics person = matrix(j).metrics(1);
    const bool better = !found || person.dice > choice.person.dice ||
                        (person.dice == choice.person.dice && std::abs(grid[j] - 0.5) < std::abs(choice.threshold - 0.5));
    if (better) {
      choice = {grid[j], person};
      found = true;
    }
  }
  return choice;
}

nlohmann::json to_json(const ThresholdSweep& sweep) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t j = 0; j < person_threshold_grid().size(); ++j) {
    rows.push_back({{"threshold", person_threshold_grid()[j]}, {"person", to_json(sweep.matrix(j).metrics(1))}});
  }
  return rows;
}

std::optional<double> person_threshold_of(const nlohmann::json& meta, const std::string& file) {
  if (!meta.contains(kDecisionKey)) return std::nullopt;
  const nlohmann::json& decision = meta.at(kDecisionKey);
  if (!decision.is_object() || !decision.contains("person_threshold") || !decision.at("person_threshold").is_number() ||
      !is_person_threshold(decision.at("person_threshold").get<double>())) {
    throw InputError(file, 0, "checkpoint metadata: \"decision\" must be an object whose \"person_threshold\" is a number in (0, 1)");
  }
  return decision.at("person_threshold").get<double>();
}

nlohmann::json decision_json(double person_threshold, const std::string& split, double person_dice,
                             double argmax_person_dice) {
  return {{"person_threshold", person_threshold},
          {"chosen_on", split},
          {"person_dice", person_dice},
          {"argmax_person_dice", argmax_person_dice}};
}

}  // namespace radar4d::infer
