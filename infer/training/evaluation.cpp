#include "infer/training/evaluation.hpp"

#include <torch/torch.h>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/metrics/decision_threshold.hpp"
#include "infer/metrics/resolution_oracle.hpp"
#include "infer/metrics/segmentation_metrics.hpp"
#include "infer/model/checkpoint.hpp"
#include "infer/training/batch_tensors.hpp"
#include "infer/training/samples.hpp"

namespace radar4d::infer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kUntagged = "(none)";

// UsageError unless every tag is known to at least one sequence of the dataset.
void check_tags(const Dataset4dIndex& dataset, const std::vector<std::string>& tags) {
  std::set<std::string> known;
  for (const auto& [sequence, sequence_tags] : dataset.tags) {
    for (const auto& [key, value] : sequence_tags) known.insert(key);
  }
  for (const std::string& tag : tags) {
    if (known.count(tag) || tag == kSplitGroupTag) continue;
    std::string names;
    for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
    throw UsageError("--by " + tag + ": no sequence of " + dataset.root.string() + " has this tag (" +
                     (names.empty() ? std::string("the dataset has no seq_tags.json tags") : "its tags: " + names) + ")");
  }
}

// The split group (kSplitGroupTag) is every sequence's: its tag, else its name, as the split
// groups them, so a scene without the tag and its twin that names it are one row.
std::string tag_value(const Dataset4dIndex& dataset, const std::string& sequence, const std::string& tag) {
  const auto tags = dataset.tags.find(sequence);
  if (tag == kSplitGroupTag) return tags == dataset.tags.end() ? sequence : split_group_of(sequence, tags->second);
  if (tags == dataset.tags.end()) return kUntagged;
  const auto value = tags->second.find(tag);
  return value == tags->second.end() ? kUntagged : value->second;
}

}  // namespace

EvalResult evaluate_tmva4d(const EvalRequest& request) {
  if (request.batch_size < 1) throw UsageError("--batch: expected at least 1");
  if (request.person_threshold && !is_person_threshold(*request.person_threshold)) {
    throw UsageError("--threshold: expected a person probability strictly between 0 and 1");
  }
  const torch::Device device = start_run(request.run).device;
  LoadedCheckpoint checkpoint = load_checkpoint(request.checkpoint);
  const Dataset4dIndex dataset = open_dataset4d(request.dataset);
  const int frames = checkpoint.net->variant().frames;
  const std::vector<SampleRef> samples = split_samples(dataset, request.split, frames);
  check_tags(dataset, request.by);
  const ViewNormalisation normalisation =
      normalisation_for(checkpoint.meta, request.checkpoint.string(), dataset, request.run.notice);
  checkpoint.net->to(device);

  // The decision rule's threshold: the option's, else the checkpoint's; none means argmax only.
  const std::optional<double> checkpoint_threshold = person_threshold_of(checkpoint.meta, request.checkpoint.string());
  const std::optional<double> threshold =
      request.person_threshold ? request.person_threshold : request.argmax_only ? std::nullopt : checkpoint_threshold;

  // Per sequence: the argmax matrix, the decision rule's, and the resolution oracle; the split's
  // and each tag value's are sums of them. The threshold sweep is the split's alone.
  struct SequenceCounts {
    ConfusionMatrix argmax = ConfusionMatrix(2);
    ConfusionMatrix decided = ConfusionMatrix(2);
    ResolutionOracle oracle;
    std::size_t frames = 0;
  };
  std::map<std::string, SequenceCounts> by_sequence;
  ThresholdSweep sweep;
  const std::vector<BatchRange> batches = make_batches(samples, request.batch_size);
  std::size_t done = 0;
  for_each_prediction(checkpoint.net, dataset, samples, batches, normalisation, /*with_masks=*/true, device,
                      [&](const SampleBatch& batch, const torch::Tensor& logits) {
                        const std::vector<std::uint8_t> predicted = predicted_labels(logits);
                        const std::vector<float> person = person_probabilities(logits);
                        const std::vector<std::uint8_t> decided =
                            threshold ? person_mask_at(person, *threshold) : std::vector<std::uint8_t>();
                        sweep.add(batch.masks, person);
                        const std::size_t pixels = batch.masks.size() / batch.size();
                        for (std::size_t b = 0; b < batch.size(); ++b) {
                          SequenceCounts& counts = by_sequence[batch.samples[b].sequence];
                          const auto truth = std::span(batch.masks).subspan(b * pixels, pixels);
                          counts.argmax.add(truth, std::span(predicted).subspan(b * pixels, pixels));
                          if (threshold) counts.decided.add(truth, std::span(decided).subspan(b * pixels, pixels));
                          counts.oracle.add(truth);
                          ++counts.frames;
                        }
                        done += batch.size();
                        if (request.run.progress) request.run.progress({static_cast<std::int64_t>(done),
                                                                static_cast<std::int64_t>(samples.size()), ""});
                      });

  // An entry of the metrics: the paper's (argmax) metrics, the decision rule's, the oracle's.
  const auto entry_json = [&](const SequenceCounts& counts) {
    json entry = metrics_json(counts.argmax, counts.frames);
    if (threshold) {
      json decision = metrics_json(counts.decided, counts.frames);
      decision.erase("frames");
      decision["person_threshold"] = *threshold;
      entry["decision"] = decision;
    }
    entry["resolution_oracle"] = to_json(counts.oracle.best());
    return entry;
  };
  const auto sum_of = [&](const auto& wanted) {
    SequenceCounts sum;
    for (const auto& [sequence, counts] : by_sequence) {
      if (!wanted(sequence)) continue;
      sum.argmax.add(counts.argmax);
      sum.decided.add(counts.decided);
      sum.oracle.add(counts.oracle);
      sum.frames += counts.frames;
    }
    return sum;
  };
  json metrics = entry_json(sum_of([](const std::string&) { return true; }));
  if (threshold) metrics["decision"]["source"] = request.person_threshold ? "--threshold" : "checkpoint";
  metrics["thresholds"] = to_json(sweep);
  metrics["split"] = request.split;
  metrics["checkpoint"] = request.checkpoint.string();
  metrics["dataset"] = dataset.root.string();
  if (!request.by.empty()) {
    json by = json::object();
    for (const std::string& tag : request.by) {
      std::set<std::string> values;
      for (const auto& [sequence, counts] : by_sequence) values.insert(tag_value(dataset, sequence, tag));
      json entries = json::object();
      for (const std::string& value : values) {
        entries[value] = entry_json(sum_of([&](const std::string& sequence) { return tag_value(dataset, sequence, tag) == value; }));
      }
      by[tag] = entries;
    }
    metrics["by"] = by;
  }
  if (!request.choose_threshold_out.empty()) {
    const ThresholdSweep::Choice chosen = sweep.best();
    const double argmax_dice = metrics.at("person").at("dice").get<double>();
    json meta = checkpoint.meta;
    meta[kDecisionKey] = decision_json(chosen.threshold, request.split, chosen.person.dice, argmax_dice);
    checkpoint.net->to(torch::kCPU);
    save_checkpoint(request.choose_threshold_out, checkpoint.net, meta);
    metrics["chosen_threshold"] = {{"person_threshold", chosen.threshold},
                                   {"person", to_json(chosen.person)},
                                   {"checkpoint", request.choose_threshold_out.string()}};
  }
  if (!request.metrics_out.empty()) {
    std::error_code ec;
    if (request.metrics_out.has_parent_path()) fs::create_directories(request.metrics_out.parent_path(), ec);
    write_file_atomically(request.metrics_out, metrics.dump(2) + "\n");
  }
  return {metrics};
}

}  // namespace radar4d::infer
