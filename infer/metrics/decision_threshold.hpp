// A person decision threshold: the rule that turns a model's class probabilities into a mask.
//
// The paper labels each pixel by argmax, which for two classes is a person probability above
// 0.5. Trained with the weighted cross-entropy (person weight about 0.98 on these datasets) a
// model over-marks person at 0.5, so a threshold chosen on the Validation split can give a much
// higher person Dice. The rule: person where the float32 person probability (the softmax
// `infer` writes to probs.npy) is greater than float32(threshold), which is what NumPy's
// `probs[1] > t` computes on those files.
//
// ThresholdSweep counts, for a fixed grid of thresholds (0.05, 0.10, ..., 0.95), the confusion
// matrix each would give, in one pass over the probabilities; best() is the threshold a
// validation split chooses. Plain C++: it scores saved probabilities without a network.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "infer/metrics/segmentation_metrics.hpp"

namespace radar4d::infer {

// The thresholds a sweep tries, ascending: k / 20 for k = 1 … 19.
const std::vector<double>& person_threshold_grid();

// A threshold the rule accepts: a finite number strictly between 0 and 1.
bool is_person_threshold(double threshold);

// 1 where person_probability > float32(threshold), else 0.
std::vector<std::uint8_t> person_mask_at(std::span<const float> person_probability, double threshold);

class ThresholdSweep {
 public:
  ThresholdSweep();

  // One frame (or batch): ground-truth labels (0 background, 1 person) and the person
  // probability of each pixel. std::invalid_argument for differing lengths or another label.
  void add(std::span<const std::uint8_t> truth, std::span<const float> person_probability);
  void add(const ThresholdSweep& other);

  // The confusion matrix of person_threshold_grid()[index].
  ConfusionMatrix matrix(std::size_t index) const;

  struct Choice {
    double threshold = 0.5;
    ClassMetrics person;
  };
  // The threshold with the highest person Dice (the one nearest 0.5 among equal ones, then the
  // lower), and its metrics.
  Choice best() const;

 private:
  // pixels_[truth][k]: pixels of that truth whose probability exceeds exactly the k lowest
  // thresholds (k = 0 … grid size); threshold j marks person those with k > j.
  std::vector<std::uint64_t> pixels_[2];
};

// [{"threshold": t, "person": {"dice", "iou", "precision", "recall"}}, ...] over the grid.
nlohmann::json to_json(const ThresholdSweep& sweep);

// A checkpoint's person decision threshold, in its metadata (infer/model/checkpoint.hpp), recorded
// by train (chosen on its validation split at the step it saved) or by `eval --choose-threshold`:
//   "decision": {"person_threshold": t, "chosen_on": split, "person_dice": d, "argmax_person_dice": a}
// nullopt when there is none: the checkpoint predicts by argmax. InputError naming `file` for a
// malformed entry (load_checkpoint checks it).
inline constexpr const char* kDecisionKey = "decision";
std::optional<double> person_threshold_of(const nlohmann::json& meta, const std::string& file);
nlohmann::json decision_json(double person_threshold, const std::string& split, double person_dice,
                             double argmax_person_dice);

}  // namespace radar4d::infer
