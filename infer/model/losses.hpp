// The training losses as the public code computes them (shared/spec/tmva4d.md, "Losses"), on
// logits (B, K, H, W) and integer targets (B, H, W):
//   wCE   Σ w_y·(−log p_y) / Σ w_y over all pixels (cross-entropy with class weights, mean
//         reduction);
//   sDice p = softmax over classes, t = one-hot + 1e-6 on every entry; per sample I = Σ p·t and
//         S = Σ (p² + t²) over classes and pixels, dice = 2I / (S + 1e-6); the loss is the batch
//         mean of (1 − dice) times its weight, 10;
//   wce_w10sdice  the mean of [wCE, 10·sDice]: 0.5·wCE + 5·mean(1 − dice).
// Torch-facing: include only where tensors are.
#pragma once

#include <torch/torch.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace radar4d::infer {

enum class LossKind { kWce, kSdice, kWceW10Sdice };

// "wce", "sdice", "wce_w10sdice" (the public code's names).
std::string_view to_string(LossKind kind);
std::optional<LossKind> loss_from_string(std::string_view name);
std::vector<std::string> loss_names();

inline constexpr double kSoftDiceWeight = 10.0;

torch::Tensor weighted_cross_entropy(const torch::Tensor& logits, const torch::Tensor& target,
                                     const torch::Tensor& class_weights);
// The batch mean of (1 − dice), unweighted.
torch::Tensor soft_dice(const torch::Tensor& logits, const torch::Tensor& target);
// The loss `kind`: wCE, 10·sDice, or 0.5·(wCE + 10·sDice). `class_weights` (K) are used by wCE.
torch::Tensor segmentation_loss(LossKind kind, const torch::Tensor& logits, const torch::Tensor& target,
                                const torch::Tensor& class_weights);

}  // namespace radar4d::infer
