// TMVA4D in LibTorch: TMVA-Net (Ouaknine et al., ICCV 2021) extended to five radar views
// with an EA-view output, in the eight variants of shared/spec/tmva4d.md. This header pulls
// in <torch/torch.h> (~20 s and 1.3 GB per unit to compile): include it only where the
// network itself is needed; infer/model/variants.hpp describes the variants without torch.
//
// Modules are registered under the public PyTorch code's attribute names, so a PyTorch
// state_dict maps one-to-one (views ea, da, ed, er, ra; `{v}` below):
//   {v}_encoding_branch.<temporal block>                       (per variant, see below)
//   {v}_encoding_branch.double_conv_block2.block.{0,1,3,4}.*
//   {v}_encoding_branch.single_conv_block1_1x1.block.{0,1}.*
//   {v}_aspp_block.{single_conv_block1_1x1, single_conv_block1_3x3, single_conv_block2_3x3,
//                   single_conv_block3_3x3}.block.{0,1}.*, {v}_aspp_block.conv1_1x1.*
//   {v}_single_conv_block1_1x1.block.{0,1}.*, ea_single_conv_block2_1x1.block.{0,1}.*
//   ea_upconv1.*, ea_double_conv_block1.block.*, ea_upconv2.* (registered, never called),
//   ea_double_conv_block2.block.*, ea_final.*
//
// Temporal blocks inside {v}_encoding_branch (only CNN-5's name is the public code's; the
// others are ours). Sequential children are numbered, LeakyReLU has no parameters:
//   CNN-1         single_conv_block0.block.{0,1}.*             ConvBlock(1, f, 3, 1, 1)
//   CNN-3         single_3dconv_block1.block.{0,1}.*           Conv3dBlock(1, f, 0)
//   CNN-5         double_3dconv_block1.block.{0,1,3,4}.*       2 × Conv3dBlock, tpad 0
//   CNN-7         triple_3dconv_block1.block.{0,1,3,4,6,7}.*   3 × Conv3dBlock, tpad 0
//   ConvLSTM      double_3dconv_block1.block.{0,1,3,4}.*       2 × Conv3dBlock, tpad 1
//                 convlstm1.*, convlstm2.*                     ConvLSTM(f→f), ConvLSTM(f→f)
//   IntConvLSTM-h convlstm1.*                                  ConvLSTM(1→h), T = 5
//                 single_3dconv_block1.block.{0,1}.*           Conv3dBlock(h, h, 0), T 5→3
//                 convlstm2.*                                  ConvLSTM(h→h), T = 3
//                 single_3dconv_block2.block.{0,1}.*           Conv3dBlock(h, h, 0), T 3→1
// A ConvLSTM layer holds `conv.weight`, `conv.bias` (Conv2d(in + h → 4h, 3×3, pad 1), gates
// in the order i, f, g, o) and the per-pixel peepholes `W_ci`, `W_cf`, `W_co` of shape
// (1, h, H, W) at the view's full input resolution.
//
// Width multiplier w: every 128-filter layer has f = max(1, round(128·w)) filters (so the
// ASPP gives 5f channels and the decoder input is 6f), the IntConvLSTM hidden size is
// max(1, round(h·w)); the classes (K = 2) and the input channel (1) stay.
#pragma once

#include <torch/torch.h>

#include <array>
#include <string>

#include "infer/model/variants.hpp"

namespace radar4d::infer {

// The five input views, in the forward argument order of the public code.
enum class RadarView { kEA, kDA, kED, kER, kRA };

inline constexpr std::array<RadarView, 5> kRadarViews = {RadarView::kEA, RadarView::kDA, RadarView::kED,
                                                         RadarView::kER, RadarView::kRA};

// "ea", "da", "ed", "er", "ra": the prefix of the view's module names.
const char* view_prefix(RadarView view);
// Input height and width of a view: EA 128×128; RA, DA 256×128; ER, ED 128×256.
std::array<std::int64_t, 2> view_size(RadarView view);
// A tensor's sizes as "(1, 5, 128, 128)", for the messages that name a wrong input.
std::string tensor_shape_text(const torch::Tensor& t);

// Conv2d(bias) → BatchNorm2d → LeakyReLU(0.01), as `block`.
struct ConvBlockImpl : torch::nn::Module {
  ConvBlockImpl(std::int64_t in, std::int64_t out, std::int64_t kernel, std::int64_t pad, std::int64_t dilation);
  torch::Tensor forward(torch::Tensor x);
  torch::nn::Sequential block;
};
TORCH_MODULE(ConvBlock);

// Two 3×3 ConvBlocks (in → out → out), as one `block` of six children.
struct DoubleConvBlockImpl : torch::nn::Module {
  DoubleConvBlockImpl(std::int64_t in, std::int64_t out);
  torch::Tensor forward(torch::Tensor x);
  torch::nn::Sequential block;
};
TORCH_MODULE(DoubleConvBlock);

// `count` × (Conv3d(3, padding (tpad, 1, 1), bias) → BatchNorm3d → LeakyReLU(0.01)), the first
// in → out, the others out → out, as one `block`. With tpad = 0 each shortens T by 2.
struct Conv3dBlocksImpl : torch::nn::Module {
  Conv3dBlocksImpl(std::int64_t in, std::int64_t out, int count, std::int64_t time_padding);
  torch::Tensor forward(torch::Tensor x);  // (B, in, T, H, W) → (B, out, T − count·(2 − 2·tpad), H, W)
  torch::nn::Sequential block;
};
TORCH_MODULE(Conv3dBlocks);

// One ConvLSTM layer (Shi et al. 2015, with per-pixel peepholes) run over a whole sequence:
// (B, in, T, H, W) → all hidden states (B, hidden, T, H, W), from h_0 = c_0 = 0.
struct ConvLstmImpl : torch::nn::Module {
  ConvLstmImpl(std::int64_t in, std::int64_t hidden, std::int64_t height, std::int64_t width);
  torch::Tensor forward(torch::Tensor x);
  std::int64_t hidden = 0;
  torch::nn::Conv2d conv{nullptr};
  torch::Tensor W_ci, W_cf, W_co;
};
TORCH_MODULE(ConvLstm);

// ASPP over the 64×64 map: 1×1, 3×3 dilations 6, 12, 18, and the global-average branch,
// concatenated in that order (5·out channels).
struct AsppBlockImpl : torch::nn::Module {
  AsppBlockImpl(std::int64_t in, std::int64_t out);
  torch::Tensor forward(torch::Tensor x);
  torch::nn::Conv2d conv1_1x1{nullptr};
  ConvBlock single_conv_block1_1x1{nullptr}, single_conv_block1_3x3{nullptr}, single_conv_block2_3x3{nullptr},
      single_conv_block3_3x3{nullptr};
};
TORCH_MODULE(AsppBlock);

// One view's encoder: temporal block, first pooling to 128×128, DoubleConvBlock, MaxPool to
// 64×64 (x2, the ASPP input) and a 1×1 ConvBlock (x3, the latent).
struct EncodingBranchImpl : torch::nn::Module {
  EncodingBranchImpl(const VariantInfo& variant, RadarView view, std::int64_t filters, std::int64_t lstm_hidden,
                     std::int64_t convlstm_time_padding = 1);
  // (B, 1, T, H, W) → {x2, x3}, each (B, f, 64, 64).
  std::pair<torch::Tensor, torch::Tensor> forward(torch::Tensor x);

  TemporalKind temporal;
  RadarView view;
  ConvBlock single_conv_block0{nullptr};
  Conv3dBlocks conv3d_block1{nullptr}, conv3d_block2{nullptr};
  ConvLstm convlstm1{nullptr}, convlstm2{nullptr};
  DoubleConvBlock double_conv_block2{nullptr};
  ConvBlock single_conv_block1_1x1{nullptr};
  torch::nn::MaxPool2d max_pool{nullptr};
};
TORCH_MODULE(EncodingBranch);

struct Tmva4dOptions {
  std::string variant = "tmva4d-cnn-5";
  double width = 1.0;
  std::int64_t classes = 2;
  // TMVA4D-ConvLSTM only: the time padding of its two 3D blocks. 1 (the spec's) keeps T = 5 for
  // the ConvLSTMs; 0 shortens it to 1 as in CNN-5 (same parameters). Other variants take 1 only.
  std::int64_t convlstm_time_padding = 1;
};

struct Tmva4dNetImpl : torch::nn::Module {
  // Throws radar4d::UsageError for an unknown variant, a width outside (0, 4] or a ConvLSTM
  // time padding other than 0 or 1 (other than 1 for a variant without ConvLSTM 3D blocks).
  explicit Tmva4dNetImpl(const Tmva4dOptions& options);

  // Each view (B, 1, T, H, W) with the variant's T and the view's H×W → logits (B, K, 128, 128)
  // in the EA view. Throws std::invalid_argument naming the view for a wrong shape.
  torch::Tensor forward(torch::Tensor ea, torch::Tensor da, torch::Tensor ed, torch::Tensor er, torch::Tensor ra);

  const VariantInfo& variant() const { return *variant_; }
  double width() const { return width_; }
  std::int64_t filters() const { return filters_; }
  std::int64_t convlstm_time_padding() const { return convlstm_time_padding_; }

  EncodingBranch ea_encoding_branch{nullptr}, da_encoding_branch{nullptr}, ed_encoding_branch{nullptr},
      er_encoding_branch{nullptr}, ra_encoding_branch{nullptr};
  AsppBlock ea_aspp_block{nullptr}, da_aspp_block{nullptr}, ed_aspp_block{nullptr}, er_aspp_block{nullptr},
      ra_aspp_block{nullptr};
  ConvBlock ea_single_conv_block1_1x1{nullptr}, da_single_conv_block1_1x1{nullptr}, ed_single_conv_block1_1x1{nullptr},
      er_single_conv_block1_1x1{nullptr}, ra_single_conv_block1_1x1{nullptr};
  ConvBlock ea_single_conv_block2_1x1{nullptr};
  torch::nn::ConvTranspose2d ea_upconv1{nullptr};
  DoubleConvBlock ea_double_conv_block1{nullptr};
  torch::nn::ConvTranspose2d ea_upconv2{nullptr};  // registered as in the public code, never called
  DoubleConvBlock ea_double_conv_block2{nullptr};
  torch::nn::Conv2d ea_final{nullptr};

 private:
  const VariantInfo* variant_;
  double width_;
  std::int64_t filters_;
  std::int64_t convlstm_time_padding_;
};
TORCH_MODULE(Tmva4dNet);

// Trainable parameters (requires_grad) of a module.
std::int64_t count_trainable_parameters(const torch::nn::Module& module);

// Trainable parameters of `variant` at `width` (the classes are K = 2), counted on a freshly
// built network. The recurrent variants allocate ~0.5 GB while counting.
std::int64_t trainable_parameters(std::string_view variant, double width = 1.0);

}  // namespace radar4d::infer
