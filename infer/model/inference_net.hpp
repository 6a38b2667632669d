// Fast CPU inference of a trained TMVA4D network (infer/model/tmva4d.hpp): the same function as
// Tmva4dNet::forward in eval mode, for all eight variants and any width, computed faster:
//   - every Conv→BatchNorm pair folded into the convolution (running statistics, the layer's eps),
//     LeakyReLU(0.01) in place, under c10::InferenceMode;
//   - every Conv3d (temporal kernel 3) rewritten as Conv2d's over its three stacked time slices,
//     weights (out, in, 3, 3, 3) → (out, 3·in, 3, 3), taps outside a padded sequence dropped (the
//     one-channel first layer as a single Conv2d with banded weights over all frames): Conv3d
//     with few channels falls off oneDNN onto an im2col path (the Conv2d form is 2–10x faster at
//     16–32 filters), and at 128 filters the channels-last Conv2d form is as fast as oneDNN's
//     Conv3d or up to ~15 % faster, so it is used at every width (bench/tmva4d_bench.cpp
//     measures the four forms);
//   - activations in channels-last memory format, which oneDNN convolves without the reorders
//     to and from its blocked layout that a contiguous NCHW tensor costs on every call;
//   - the ConvTranspose2d(2, stride 2) of the decoder as a 1×1 convolution and a pixel shuffle,
//     the views' first (padded, one-axis) max-pool as elementwise maxima of strided views, and
//     the ASPP's global-average branch convolved on its single pooled pixel;
//   - ConvLSTM layers keep their recurrence (with peepholes); the first step, whose h and c are
//     zero, convolves the input part of the gate weights only.
// Outputs agree with Tmva4dNet to float rounding (tests/infer/model/test_inference_net.cpp).
//
// The header includes only <ATen/core/Tensor.h> (~6–10 s and 0.3 GB per unit to compile, against
// ~20–60 s and 1.1–1.3 GB for <torch/torch.h>); at::Tensor is torch::Tensor.
#pragma once

#include <ATen/core/Tensor.h>

#include <memory>

namespace radar4d::infer {

struct Tmva4dNetImpl;

class Tmva4dInference {
 public:
  // Copies and folds the weights of `net` (its train/eval flag does not matter: batch norm always
  // uses the running statistics), so `net` may be changed or dropped afterwards. For the
  // recurrent variants the copy holds the peepholes too (~0.5 GB at full width).
  explicit Tmva4dInference(const Tmva4dNetImpl& net);
  ~Tmva4dInference();
  Tmva4dInference(Tmva4dInference&&) noexcept;
  Tmva4dInference& operator=(Tmva4dInference&&) noexcept;

  // The inputs of Tmva4dNet::forward: each view (B, 1, T, H, W), float, CPU, with the variant's T
  // and the view's H×W, in the order EA, DA, ED, ER, RA. Returns the logits (B, K, 128, 128),
  // contiguous. Throws std::invalid_argument naming the view for a wrong shape. The result is an
  // inference tensor (c10::InferenceMode): read it freely, clone() it before modifying it in place
  // outside inference mode. Safe to call from several threads at once.
  at::Tensor forward(const at::Tensor& ea, const at::Tensor& da, const at::Tensor& ed, const at::Tensor& er,
                     const at::Tensor& ra) const;
  // softmax over the classes of forward(...): (B, K, 128, 128).
  at::Tensor probabilities(const at::Tensor& ea, const at::Tensor& da, const at::Tensor& ed, const at::Tensor& er,
                           const at::Tensor& ra) const;

 private:
  struct Network;
  std::unique_ptr<const Network> network_;
};

// Sets LibTorch's intra-op threads to `threads` (0: std::thread::hardware_concurrency()) unless
// they already are, and the inter-op pool to the same count the first time it is called, when
// nothing has started or sized that pool yet (LibTorch allows that only once per process).
// Returns the intra-op thread count in effect.
int set_inference_threads(int threads);

// Makes glibc's malloc keep freed memory for the next allocation instead of returning it to the
// kernel (mmap threshold 1 GiB, heap never trimmed). Otherwise every activation above the mmap
// threshold (CNN-5's first layer makes ~50 MB per view at full width) comes from fresh pages
// whose first touch costs a page fault per 4 KB, frame after frame: ~50k faults and about 0.2 s
// per full-width CNN-5 frame for Tmva4dInference, ~165k for Tmva4dNet. Process-wide, and the
// process keeps its peak heap: for programs that run networks repeatedly. Returns false where
// the C library is not glibc.
bool keep_freed_memory_for_reuse();

}  // namespace radar4d::infer
