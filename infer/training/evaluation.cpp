#include "infer/training/evaluation.hpp"

#include <torch/torch.h>

#include <map>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "infer/dataset/dataset4d.hpp"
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
    if (known.count(tag)) continue;
    std::string names;
    for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
    throw UsageError("--by " + tag + ": no sequence of " + dataset.root.string() + " has this tag (" +
                     (names.empty() ? std::string("the dataset has no seq_tags.json tags") : "its tags: " + names) + ")");
  }
}

std::string tag_value(const Dataset4dIndex& dataset, const std::string& sequence, const std::string& tag) {
  const auto tags = dataset.tags.find(sequence);
  if (tags == dataset.tags.end()) return kUntagged;
  const auto value = tags->second.find(tag);
  return value == tags->second.end() ? kUntagged : value->second;
}

}  // namespace

EvalResult evaluate_tmva4d(const EvalRequest& request) {
  if (request.batch_size < 1) throw UsageError("--batch: expected at least 1");
  const torch::Device device = start_run(request.run).device;
  LoadedCheckpoint checkpoint = load_checkpoint(request.checkpoint);
  const Dataset4dIndex dataset = open_dataset4d(request.dataset);
  const int frames = checkpoint.net->variant().frames;
  const std::vector<SampleRef> samples = split_samples(dataset, request.split, frames);
  check_tags(dataset, request.by);
  const ViewNormalisation normalisation =
      normalisation_for(checkpoint.meta, request.checkpoint.string(), dataset, request.run.notice);
  checkpoint.net->to(device);

  // One matrix (and resolution oracle) per sequence; the split's and each tag value's are sums of them.
  std::map<std::string, ConfusionMatrix> by_sequence;
  const ResolutionOracle no_masks_yet;
  std::map<std::string, ResolutionOracle> oracle_by_sequence;
  std::map<std::string, std::size_t> frames_by_sequence;
  const std::vector<BatchRange> batches = make_batches(samples, request.batch_size);
  std::size_t done = 0;
  for_each_prediction(checkpoint.net, dataset, samples, batches, normalisation, /*with_masks=*/true, device,
                      [&](const SampleBatch& batch, const torch::Tensor& logits) {
                        const std::vector<std::uint8_t> predicted = predicted_labels(logits);
                        const std::size_t pixels = batch.masks.size() / batch.size();
                        for (std::size_t b = 0; b < batch.size(); ++b) {
                          const std::string& sequence = batch.samples[b].sequence;
                          auto [matrix, inserted] = by_sequence.try_emplace(sequence, 2);
                          matrix->second.add(std::span(batch.masks).subspan(b * pixels, pixels),
                                             std::span(predicted).subspan(b * pixels, pixels));
                          oracle_by_sequence.try_emplace(sequence, no_masks_yet)
                              .first->second.add(std::span(batch.masks).subspan(b * pixels, pixels));
                          ++frames_by_sequence[sequence];
                        }
                        done += batch.size();
                        if (request.run.progress) request.run.progress({static_cast<std::int64_t>(done),
                                                                static_cast<std::int64_t>(samples.size()), ""});
                      });

  ConfusionMatrix total(2);
  for (const auto& [sequence, matrix] : by_sequence) total.add(matrix);
  ResolutionOracle total_oracle = no_masks_yet;
  for (const auto& [sequence, oracle] : oracle_by_sequence) total_oracle.add(oracle);
  json metrics = metrics_json(total, samples.size());
  metrics["resolution_oracle"] = to_json(total_oracle.best());
  metrics["split"] = request.split;
  metrics["checkpoint"] = request.checkpoint.string();
  metrics["dataset"] = dataset.root.string();
  if (!request.by.empty()) {
    json by = json::object();
    for (const std::string& tag : request.by) {
      std::map<std::string, ConfusionMatrix> matrices;
      std::map<std::string, ResolutionOracle> oracles;
      std::map<std::string, std::size_t> counts;
      for (const auto& [sequence, matrix] : by_sequence) {
        const std::string value = tag_value(dataset, sequence, tag);
        matrices.try_emplace(value, 2).first->second.add(matrix);
        oracles.try_emplace(value, no_masks_yet).first->second.add(oracle_by_sequence.at(sequence));
        counts[value] += frames_by_sequence.at(sequence);
      }
      json values = json::object();
      for (const auto& [value, matrix] : matrices) {
        values[value] = metrics_json(matrix, counts.at(value));
        values[value]["resolution_oracle"] = to_json(oracles.at(value).best());
      }
      by[tag] = values;
    }
    metrics["by"] = by;
  }
  if (!request.metrics_out.empty()) {
    std::error_code ec;
    if (request.metrics_out.has_parent_path()) fs::create_directories(request.metrics_out.parent_path(), ec);
    write_file_atomically(request.metrics_out, metrics.dump(2) + "\n");
  }
  return {metrics};
}

}  // namespace radar4d::infer
