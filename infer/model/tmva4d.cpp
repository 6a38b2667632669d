// TMVA4D networks (infer/model/tmva4d.hpp), built exactly as shared/spec/tmva4d.md fixes them.
#include "infer/model/tmva4d.hpp"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"

namespace radar4d::infer {
namespace {

namespace F = torch::nn::functional;

torch::nn::LeakyReLU leaky_relu() {
  return torch::nn::LeakyReLU(torch::nn::LeakyReLUOptions().negative_slope(0.01).inplace(true));
}

void check_input(const torch::Tensor& x, RadarView view, int frames, std::int64_t batch) {
  const auto [h, w] = view_size(view);
  const bool ok = x.defined() && x.dim() == 5 && x.size(0) == batch && x.size(1) == 1 && x.size(2) == frames &&
                  x.size(3) == h && x.size(4) == w;
  if (!ok) {
    std::ostringstream s;
    s << "TMVA4D: the " << view_prefix(view) << " input must be (B, 1, " << frames << ", " << h << ", " << w
      << ") with B = " << batch << ", got " << (x.defined() ? tensor_shape_text(x) : std::string("an undefined tensor"));
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

std::string tensor_shape_text(const torch::Tensor& t) {
  std::ostringstream s;
  s << "(";
  for (std::int64_t d = 0; d < t.dim(); ++d) s << (d ? ", " : "") << t.size(d);
  s << ")";
  return s.str();
}

const char* view_prefix(RadarView view) {
  switch (view) {
    case RadarView::kEA: return "ea";
    case RadarView::kDA: return "da";
    case RadarView::kED: return "ed";
    case RadarView::kER: return "er";
    case RadarView::kRA: return "ra";
  }
  throw std::logic_error("view_prefix: bad view");
}

std::array<std::int64_t, 2> view_size(RadarView view) {
  switch (view) {
    case RadarView::kEA: return {128, 128};
    case RadarView::kDA:
    case RadarView::kRA: return {256, 128};
    case RadarView::kED:
    case RadarView::kER: return {128, 256};
  }
  throw std::logic_error("view_size: bad view");
}

ConvBlockImpl::ConvBlockImpl(std::int64_t in, std::int64_t out, std::int64_t kernel, std::int64_t pad,
                             std::int64_t dilation) {
  block = register_module(
      "block", torch::nn::Sequential(
                   torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).padding(pad).dilation(dilation)),
                   torch::nn::BatchNorm2d(out), leaky_relu()));
}

torch::Tensor ConvBlockImpl::forward(torch::Tensor x) { return block->forward(x); }

DoubleConvBlockImpl::DoubleConvBlockImpl(std::int64_t in, std::int64_t out) {
  block = register_module(
      "block", torch::nn::Sequential(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3).padding(1)),
                                     torch::nn::BatchNorm2d(out), leaky_relu(),
                                     torch::nn::Conv2d(torch::nn::Conv2dOptions(out, out, 3).padding(1)),
                                     torch::nn::BatchNorm2d(out), leaky_relu()));
}

torch::Tensor DoubleConvBlockImpl::forward(torch::Tensor x) { return block->forward(x); }

Conv3dBlocksImpl::Conv3dBlocksImpl(std::int64_t in, std::int64_t out, int count, std::int64_t time_padding) {
  torch::nn::Sequential seq;
  for (int i = 0; i < count; ++i) {
    seq->push_back(torch::nn::Conv3d(
        torch::nn::Conv3dOptions(i == 0 ? in : out, out, 3).padding({time_padding, 1, 1})));
    seq->push_back(torch::nn::BatchNorm3d(out));
    seq->push_back(leaky_relu());
  }
  block = register_module("block", seq);
}

torch::Tensor Conv3dBlocksImpl::forward(torch::Tensor x) { return block->forward(x); }

ConvLstmImpl::ConvLstmImpl(std::int64_t in, std::int64_t hidden_channels, std::int64_t height, std::int64_t width)
    : hidden(hidden_channels) {
  conv = register_module("conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(in + hidden, 4 * hidden, 3).padding(1)));
  W_ci = register_parameter("W_ci", torch::zeros({1, hidden, height, width}));
  W_cf = register_parameter("W_cf", torch::zeros({1, hidden, height, width}));
  W_co = register_parameter("W_co", torch::zeros({1, hidden, height, width}));
}

torch::Tensor ConvLstmImpl::forward(torch::Tensor x) {
  if (x.dim() != 5 || x.size(3) != W_ci.size(2) || x.size(4) != W_ci.size(3)) {
    throw std::invalid_argument("ConvLSTM: input must be (B, C, T, " + std::to_string(W_ci.size(2)) + ", " +
                                std::to_string(W_ci.size(3)) + "), got " + tensor_shape_text(x));
  }
  const std::int64_t batch = x.size(0), frames = x.size(2);
  torch::Tensor h = torch::zeros({batch, hidden, x.size(3), x.size(4)}, x.options());
  torch::Tensor c = torch::zeros_like(h);
  std::vector<torch::Tensor> states;
  states.reserve(static_cast<std::size_t>(frames));
  for (std::int64_t t = 0; t < frames; ++t) {
    const std::vector<torch::Tensor> gates = conv->forward(torch::cat({x.select(2, t), h}, 1)).chunk(4, 1);
    const torch::Tensor i = torch::sigmoid(gates[0] + W_ci * c);
    const torch::Tensor f = torch::sigmoid(gates[1] + W_cf * c);
    c = f * c + i * torch::tanh(gates[2]);
    const torch::Tensor o = torch::sigmoid(gates[3] + W_co * c);
    h = o * torch::tanh(c);
    states.push_back(h);
  }
  return torch::stack(states, 2);
}

AsppBlockImpl::AsppBlockImpl(std::int64_t in, std::int64_t out) {
  // Registered in the public code's order.
  conv1_1x1 = register_module("conv1_1x1", torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 1)));
  single_conv_block1_1x1 = register_module("single_conv_block1_1x1", ConvBlock(in, out, 1, 0, 1));
  single_conv_block1_3x3 = register_module("single_conv_block1_3x3", ConvBlock(in, out, 3, 6, 6));
  single_conv_block2_3x3 = register_module("single_conv_block2_3x3", ConvBlock(in, out, 3, 12, 12));
  single_conv_block3_3x3 = register_module("single_conv_block3_3x3", ConvBlock(in, out, 3, 18, 18));
}

torch::Tensor AsppBlockImpl::forward(torch::Tensor x) {
  // Global average over the map, bilinearly upsampled back to its size (a constant map).
  torch::Tensor pooled = F::interpolate(F::adaptive_avg_pool2d(x, F::AdaptiveAvgPool2dFuncOptions(1)),
                                        F::InterpolateFuncOptions()
                                            .size(std::vector<std::int64_t>{x.size(2), x.size(3)})
                                            .mode(torch::kBilinear)
                                            .align_corners(false));
  pooled = conv1_1x1->forward(pooled);
  return torch::cat({single_conv_block1_1x1->forward(x), single_conv_block1_3x3->forward(x),
                     single_conv_block2_3x3->forward(x), single_conv_block3_3x3->forward(x), pooled},
                    1);
}

EncodingBranchImpl::EncodingBranchImpl(const VariantInfo& variant, RadarView view_, std::int64_t filters,
                                       std::int64_t lstm_hidden, std::int64_t convlstm_time_padding)
    : temporal(variant.temporal), view(view_) {
  const auto [height, width] = view_size(view);
  std::int64_t channels = filters;  // channels the temporal block hands to double_conv_block2
  switch (temporal) {
    case TemporalKind::kConv2d:
      single_conv_block0 = register_module("single_conv_block0", ConvBlock(1, filters, 3, 1, 1));
      break;
    case TemporalKind::kConv3d: {
      static const char* const names[] = {"single_3dconv_block1", "double_3dconv_block1", "triple_3dconv_block1"};
      if (variant.conv3d_blocks < 1 || variant.conv3d_blocks > 3) throw std::logic_error("TMVA4D: bad 3D block count");
      conv3d_block1 = register_module(names[variant.conv3d_blocks - 1], Conv3dBlocks(1, filters, variant.conv3d_blocks, 0));
      break;
    }
    case TemporalKind::kConvLstm:
      conv3d_block1 =
          register_module("double_3dconv_block1", Conv3dBlocks(1, filters, 2, convlstm_time_padding));
      convlstm1 = register_module("convlstm1", ConvLstm(filters, filters, height, width));
      convlstm2 = register_module("convlstm2", ConvLstm(filters, filters, height, width));
      break;
    case TemporalKind::kIntConvLstm:
      convlstm1 = register_module("convlstm1", ConvLstm(1, lstm_hidden, height, width));
      conv3d_block1 = register_module("single_3dconv_block1", Conv3dBlocks(lstm_hidden, lstm_hidden, 1, 0));
      convlstm2 = register_module("convlstm2", ConvLstm(lstm_hidden, lstm_hidden, height, width));
      conv3d_block2 = register_module("single_3dconv_block2", Conv3dBlocks(lstm_hidden, lstm_hidden, 1, 0));
      channels = lstm_hidden;
      break;
  }
  double_conv_block2 = register_module("double_conv_block2", DoubleConvBlock(channels, filters));
  single_conv_block1_1x1 = register_module("single_conv_block1_1x1", ConvBlock(filters, filters, 1, 0, 1));
  max_pool = register_module("max_pool", torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions(2).stride(2)));
}

std::pair<torch::Tensor, torch::Tensor> EncodingBranchImpl::forward(torch::Tensor x) {
  switch (temporal) {
    case TemporalKind::kConv2d: x = single_conv_block0->forward(x.select(2, 0)); break;
    case TemporalKind::kConv3d: x = conv3d_block1->forward(x).select(2, 0); break;
    case TemporalKind::kConvLstm:
      x = convlstm2->forward(convlstm1->forward(conv3d_block1->forward(x))).select(2, -1);  // last hidden state
      break;
    case TemporalKind::kIntConvLstm:
      x = convlstm1->forward(x);
      x = conv3d_block1->forward(x);
      x = convlstm2->forward(x);
      x = conv3d_block2->forward(x).select(2, 0);
      break;
  }
  // First pooling to 128×128: zero padding after the activation, then a one-axis max pool.
  switch (view) {
    case RadarView::kEA: break;
    case RadarView::kRA:
    case RadarView::kDA:  // 256×128: one column on the right, pool rows
      x = F::max_pool2d(F::pad(x, F::PadFuncOptions({0, 1, 0, 0})), F::MaxPool2dFuncOptions(2).stride({2, 1}));
      break;
    case RadarView::kER:
    case RadarView::kED:  // 128×256: one row at the bottom, pool columns
      x = F::max_pool2d(F::pad(x, F::PadFuncOptions({0, 0, 0, 1})), F::MaxPool2dFuncOptions(2).stride({1, 2}));
      break;
  }
  torch::Tensor x2 = max_pool->forward(double_conv_block2->forward(x));
  torch::Tensor x3 = single_conv_block1_1x1->forward(x2);
  return {x2, x3};
}

Tmva4dNetImpl::Tmva4dNetImpl(const Tmva4dOptions& options)
    : variant_(&tmva4d_variant(options.variant)),
      width_(options.width),
      filters_(scaled_channels(128, options.width)),
      convlstm_time_padding_(options.convlstm_time_padding) {
  if (options.classes < 1) throw std::invalid_argument("TMVA4D: classes must be at least 1");
  if (const std::string error = convlstm_time_padding_error(*variant_, convlstm_time_padding_); !error.empty()) {
    throw UsageError("ConvLSTM time padding " + std::to_string(convlstm_time_padding_) + " for " + variant_->name + ": " + error);
  }
  const std::int64_t f = filters_;
  const std::int64_t h = variant_->lstm_hidden > 0 ? scaled_channels(variant_->lstm_hidden, width_) : 0;
  EncodingBranch* branches[] = {&ea_encoding_branch, &da_encoding_branch, &ed_encoding_branch, &er_encoding_branch,
                                &ra_encoding_branch};
  AsppBlock* aspps[] = {&ea_aspp_block, &da_aspp_block, &ed_aspp_block, &er_aspp_block, &ra_aspp_block};
  ConvBlock* heads[] = {&ea_single_conv_block1_1x1, &da_single_conv_block1_1x1, &ed_single_conv_block1_1x1,
                        &er_single_conv_block1_1x1, &ra_single_conv_block1_1x1};
  for (std::size_t v = 0; v < kRadarViews.size(); ++v) {
    const std::string prefix = view_prefix(kRadarViews[v]);
    *branches[v] = register_module(prefix + "_encoding_branch", EncodingBranch(*variant_, kRadarViews[v], f, h, convlstm_time_padding_));
  }
  for (std::size_t v = 0; v < kRadarViews.size(); ++v) {
    *aspps[v] = register_module(std::string(view_prefix(kRadarViews[v])) + "_aspp_block", AsppBlock(f, f));
  }
  for (std::size_t v = 0; v < kRadarViews.size(); ++v) {
    *heads[v] = register_module(std::string(view_prefix(kRadarViews[v])) + "_single_conv_block1_1x1",
                                ConvBlock(5 * f, f, 1, 0, 1));
  }
  ea_single_conv_block2_1x1 = register_module("ea_single_conv_block2_1x1", ConvBlock(5 * f, f, 1, 0, 1));
  ea_upconv1 = register_module("ea_upconv1",
                               torch::nn::ConvTranspose2d(torch::nn::ConvTranspose2dOptions(6 * f, f, 2).stride(2)));
  ea_double_conv_block1 = register_module("ea_double_conv_block1", DoubleConvBlock(f, f));
  ea_upconv2 = register_module("ea_upconv2",
                               torch::nn::ConvTranspose2d(torch::nn::ConvTranspose2dOptions(f, f, 2).stride(2)));
  ea_double_conv_block2 = register_module("ea_double_conv_block2", DoubleConvBlock(f, f));
  ea_final = register_module("ea_final", torch::nn::Conv2d(torch::nn::Conv2dOptions(f, options.classes, 1)));

  // Xavier-uniform weights and zero bias for the Conv2d layers only (ConvLSTM gates included);
  // Conv3d, ConvTranspose2d and BatchNorm keep LibTorch's defaults, peepholes start at zero.
  torch::NoGradGuard no_grad;
  for (const auto& module : modules(/*include_self=*/false)) {
    if (auto* conv = module->as<torch::nn::Conv2dImpl>()) {
      torch::nn::init::xavier_uniform_(conv->weight);
      if (conv->bias.defined()) torch::nn::init::zeros_(conv->bias);
    }
  }
}

torch::Tensor Tmva4dNetImpl::forward(torch::Tensor ea, torch::Tensor da, torch::Tensor ed, torch::Tensor er,
                                     torch::Tensor ra) {
  const std::int64_t batch = ea.defined() && ea.dim() > 0 ? ea.size(0) : -1;
  const torch::Tensor* inputs[] = {&ea, &da, &ed, &er, &ra};
  for (std::size_t v = 0; v < kRadarViews.size(); ++v) check_input(*inputs[v], kRadarViews[v], variant_->frames, batch);

  EncodingBranch branches[] = {ea_encoding_branch, da_encoding_branch, ed_encoding_branch, er_encoding_branch,
                               ra_encoding_branch};
  AsppBlock aspps[] = {ea_aspp_block, da_aspp_block, ed_aspp_block, er_aspp_block, ra_aspp_block};
  ConvBlock heads[] = {ea_single_conv_block1_1x1, da_single_conv_block1_1x1, ed_single_conv_block1_1x1,
                       er_single_conv_block1_1x1, ra_single_conv_block1_1x1};
  std::vector<torch::Tensor> latents, features;
  for (std::size_t v = 0; v < kRadarViews.size(); ++v) {
    auto [x2, x3] = branches[v]->forward(*inputs[v]);
    latents.push_back(x3);
    features.push_back(heads[v]->forward(aspps[v]->forward(x2)));
  }
  const torch::Tensor z = ea_single_conv_block2_1x1->forward(torch::cat(latents, 1));
  // concat(y_EA, z, y_DA, y_ED, y_ER, y_RA)
  torch::Tensor x = torch::cat({features[0], z, features[1], features[2], features[3], features[4]}, 1);
  x = ea_upconv1->forward(x);
  x = ea_double_conv_block1->forward(x);
  x = ea_double_conv_block2->forward(x);
  return ea_final->forward(x);
}

std::int64_t count_trainable_parameters(const torch::nn::Module& module) {
  std::int64_t total = 0;
  for (const torch::Tensor& p : module.parameters(/*recurse=*/true)) {
    if (p.requires_grad()) total += p.numel();
  }
  return total;
}

std::int64_t trainable_parameters(std::string_view variant, double width) {
  Tmva4dNet net(Tmva4dOptions{std::string(variant), width});
  return count_trainable_parameters(*net);
}

}  // namespace radar4d::infer
