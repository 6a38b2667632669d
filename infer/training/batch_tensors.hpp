// Between SampleBatch (infer/training/samples.hpp, plain C++) and the networks: a batch as the
// five input tensors in the network's argument order, the masks as targets, and the device and
// device setting that training, evaluation and inference share (threads: set_inference_threads
// of infer/model/inference_net.hpp). Torch-facing.
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "infer/heatmap/heatmaps.hpp"
#include "infer/model/network_module.hpp"
#include "infer/model/tmva4d.hpp"
#include "infer/training/samples.hpp"

namespace radar4d::infer {

// The dataset view that feeds a network input (the two enums list the views in different
// orders: the Dataset4d layout's and the public code's forward arguments).
View dataset_view(RadarView view);

// Each view (B, 1, T, H, W) float32, indexed by RadarView (EA, DA, ED, ER, RA), on `device`.
std::array<torch::Tensor, 5> network_inputs(const SampleBatch& batch, const torch::Device& device);
// The masks (B, 128, 128) as int64 class indices (0 background, 1 person), on `device`.
torch::Tensor mask_targets(const SampleBatch& batch, const torch::Device& device);
// net(EA, DA, ED, ER, RA).
torch::Tensor forward(Tmva4dNet& net, const std::array<torch::Tensor, 5>& inputs);

// The class of each pixel (argmax over the classes) of logits (B, K, H, W): B·H·W values on the CPU.
std::vector<std::uint8_t> predicted_labels(const torch::Tensor& logits);
// The person probability (softmax over the two classes, float32, as infer writes to probs.npy)
// of each pixel of two-class logits (B, 2, H, W): B·H·W values on the CPU.
std::vector<float> person_probabilities(const torch::Tensor& logits);
// The mask a checkpoint's decision rule gives: person_mask_at(person_probabilities, threshold)
// with a person threshold, else predicted_labels (argmax).
std::vector<std::uint8_t> decided_labels(const torch::Tensor& logits, std::optional<double> person_threshold);

// Runs `net` in eval mode without gradients over `batches` of `samples` (on the CPU through
// Tmva4dInference, infer/model/inference_net.hpp): loads each batch (with its masks when
// `with_masks`) and hands it to `consume` with its logits (B, K, 128, 128) on the CPU, read-only.
// The net's training mode is restored afterwards. Returns the seconds spent in the network
// (forward and the copy of its output to the CPU), not in reading or `consume`.
double for_each_prediction(Tmva4dNet& net, const Dataset4dIndex& dataset, std::span<const SampleRef> samples,
                           std::span<const BatchRange> batches, const ViewNormalisation& normalisation, bool with_masks,
                           const torch::Device& device,
                           const std::function<void(const SampleBatch& batch, const torch::Tensor& logits)>& consume);

// "cpu" or "cuda". UsageError naming --device for anything else, and for cuda when this
// LibTorch has no CUDA or sees no GPU.
torch::Device select_device(const std::string& name);

// What a run (train, eval, infer) computes on.
struct RunSetup {
  torch::Device device;
  int threads;  // LibTorch's intra-op threads in effect
};
// Selects run.device, sets the threads (set_inference_threads) and keeps freed memory for reuse
// (keep_freed_memory_for_reuse: a run allocates the same activations batch after batch).
RunSetup start_run(const RunOptions& run);

}  // namespace radar4d::infer
