#include "infer/training/batch_tensors.hpp"

#include <chrono>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "infer/metrics/decision_threshold.hpp"
#include "infer/model/inference_net.hpp"

namespace radar4d::infer {

View dataset_view(RadarView view) {
  for (View v : kViews) {
    if (short_name(v) == std::string_view(view_prefix(view))) return v;
  }
  throw std::logic_error("dataset_view: no dataset view for a network input");
}

std::array<torch::Tensor, 5> network_inputs(const SampleBatch& batch, const torch::Device& device) {
  std::array<torch::Tensor, 5> inputs;
  for (std::size_t i = 0; i < kRadarViews.size(); ++i) {
    const std::size_t v = static_cast<std::size_t>(dataset_view(kRadarViews[i]));
    const GridShape shape = batch.shapes[v];
    // from_blob borrows the batch's storage; clone() (or the copy to the device) owns it.
    const torch::Tensor view =
        torch::from_blob(const_cast<float*>(batch.views[v].data()),
                         {static_cast<std::int64_t>(batch.size()), 1, batch.frames, shape.rows, shape.cols}, torch::kFloat32);
    inputs[i] = device.is_cpu() ? view.clone() : view.to(device);
  }
  return inputs;
}

torch::Tensor mask_targets(const SampleBatch& batch, const torch::Device& device) {
  if (batch.masks.empty()) throw std::logic_error("mask_targets: the batch was loaded without masks");
  const torch::Tensor masks =
      torch::from_blob(const_cast<std::uint8_t*>(batch.masks.data()),
                       {static_cast<std::int64_t>(batch.size()), batch.mask_shape.rows, batch.mask_shape.cols}, torch::kUInt8);
  return masks.to(device, torch::kInt64);
}

torch::Tensor forward(Tmva4dNet& net, const std::array<torch::Tensor, 5>& inputs) {
  return net->forward(inputs[0], inputs[1], inputs[2], inputs[3], inputs[4]);
}

std::vector<std::uint8_t> predicted_labels(const torch::Tensor& logits) {
  const torch::Tensor labels = logits.argmax(1).to(torch::kCPU, torch::kUInt8).contiguous();
  return {labels.data_ptr<std::uint8_t>(), labels.data_ptr<std::uint8_t>() + labels.numel()};
}

std::vector<float> person_probabilities(const torch::Tensor& logits) {
  const torch::Tensor person = torch::softmax(logits, 1).select(1, 1).to(torch::kCPU).contiguous();
  return {person.data_ptr<float>(), person.data_ptr<float>() + person.numel()};
}

std::vector<std::uint8_t> decided_labels(const torch::Tensor& logits, std::optional<double> person_threshold) {
  return person_threshold ? person_mask_at(person_probabilities(logits), *person_threshold) : predicted_labels(logits);
}

double for_each_prediction(Tmva4dNet& net, const Dataset4dIndex& dataset, std::span<const SampleRef> samples,
                           std::span<const BatchRange> batches, const ViewNormalisation& normalisation, bool with_masks,
                           const torch::Device& device,
                           const std::function<void(const SampleBatch& batch, const torch::Tensor& logits)>& consume) {
  // On the CPU the batch-norm-folded copy computes the same function several times faster; it
  // takes CPU tensors only, so other devices run the network itself in eval mode.
  std::optional<Tmva4dInference> folded;
  if (device.is_cpu()) folded.emplace(*net);
  const bool was_training = net->is_training();
  net->eval();
  torch::NoGradGuard no_grad;
  double network_seconds = 0.0;
  for (const BatchRange& range : batches) {
    const SampleBatch batch =
        load_batch(dataset, samples.subspan(range.begin, range.size()), net->variant().frames, normalisation, with_masks);
    const std::array<torch::Tensor, 5> inputs = network_inputs(batch, device);
    const auto started = std::chrono::steady_clock::now();
    const torch::Tensor logits = folded ? folded->forward(inputs[0], inputs[1], inputs[2], inputs[3], inputs[4])
                                        : forward(net, inputs).to(torch::kCPU);
    network_seconds += seconds_since(started);
    consume(batch, logits);
  }
  net->train(was_training);
  return network_seconds;
}

torch::Device select_device(const std::string& name) {
  if (name == "cpu") return torch::kCPU;
  if (name == "cuda") {
    if (!torch::cuda::is_available()) {
      throw UsageError("--device cuda: this build's LibTorch has no CUDA (or no GPU visible); use --device cpu");
    }
    return torch::kCUDA;
  }
  throw UsageError("--device: expected cpu or cuda, got '" + name + "'");
}

RunSetup start_run(const RunOptions& run) {
  RunSetup setup{select_device(run.device), set_inference_threads(run.threads)};
  keep_freed_memory_for_reuse();
  return setup;
}

}  // namespace radar4d::infer
