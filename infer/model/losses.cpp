#include "infer/model/losses.hpp"

#include <array>
#include <stdexcept>

namespace radar4d::infer {
namespace {

constexpr std::array<std::pair<LossKind, std::string_view>, 3> kNames = {
    {{LossKind::kWce, "wce"}, {LossKind::kSdice, "sdice"}, {LossKind::kWceW10Sdice, "wce_w10sdice"}}};

void check_shapes(const torch::Tensor& logits, const torch::Tensor& target) {
  if (logits.dim() != 4 || target.dim() != 3 || logits.size(0) != target.size(0) || logits.size(2) != target.size(1) ||
      logits.size(3) != target.size(2)) {
    throw std::invalid_argument("loss: logits must be (B, K, H, W) and targets (B, H, W) of the same B, H, W");
  }
}

}  // namespace

std::string_view to_string(LossKind kind) {
  for (const auto& [k, name] : kNames) {
    if (k == kind) return name;
  }
  return "?";
}

std::optional<LossKind> loss_from_string(std::string_view name) {
  for (const auto& [k, n] : kNames) {
    if (n == name) return k;
  }
  return std::nullopt;
}

std::vector<std::string> loss_names() {
  std::vector<std::string> out;
  for (const auto& [k, name] : kNames) out.emplace_back(name);
  return out;
}

torch::Tensor weighted_cross_entropy(const torch::Tensor& logits, const torch::Tensor& target,
                                     const torch::Tensor& class_weights) {
  check_shapes(logits, target);
  namespace F = torch::nn::functional;
  return F::cross_entropy(logits, target.to(torch::kLong),
                          F::CrossEntropyFuncOptions().weight(class_weights.to(logits.options())));
}

torch::Tensor soft_dice(const torch::Tensor& logits, const torch::Tensor& target) {
  check_shapes(logits, target);
  constexpr double kEpsilon = 1e-6;
  const torch::Tensor p = torch::softmax(logits, 1);
  const torch::Tensor t =
      torch::one_hot(target.to(torch::kLong), logits.size(1)).permute({0, 3, 1, 2}).to(logits.dtype()) + kEpsilon;
  const torch::Tensor intersection = (p * t).sum({1, 2, 3});
  const torch::Tensor sum = (p * p + t * t).sum({1, 2, 3});
  const torch::Tensor dice = 2.0 * intersection / (sum + kEpsilon);
  return (1.0 - dice).mean();
}

torch::Tensor segmentation_loss(LossKind kind, const torch::Tensor& logits, const torch::Tensor& target,
                                const torch::Tensor& class_weights) {
  switch (kind) {
    case LossKind::kWce: return weighted_cross_entropy(logits, target, class_weights);
    case LossKind::kSdice: return kSoftDiceWeight * soft_dice(logits, target);
    case LossKind::kWceW10Sdice:
      return 0.5 * (weighted_cross_entropy(logits, target, class_weights) + kSoftDiceWeight * soft_dice(logits, target));
  }
  throw std::logic_error("segmentation_loss: unknown loss");
}

}  // namespace radar4d::infer
