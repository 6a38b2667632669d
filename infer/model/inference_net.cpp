// Fast TMVA4D inference (infer/model/inference_net.hpp): the network's layers, folded and
// rewritten once at construction, applied to channels-last activations.
#include "infer/model/inference_net.hpp"

#include <ATen/Parallel.h>
#include <c10/core/InferenceMode.h>
#include <torch/torch.h>

#include <algorithm>
#include <array>
#include <climits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <variant>
#include <vector>

#include <dlfcn.h>

#include "infer/model/tmva4d.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace radar4d::infer {
namespace {

using torch::Tensor;

constexpr double kLeakySlope = 0.01;
constexpr auto kChannelsLast = at::MemoryFormat::ChannelsLast;

Tensor leaky_relu_in_place(Tensor x) { return torch::leaky_relu_(x, kLeakySlope); }

// oneDNN answers channels-last input or weights with channels-last output, except where one input
// channel makes the two layouts coincide; then the layout is forced, so that every activation
// stays channels-last (contiguous(...) is free when it already is).
Tensor conv2d_channels_last(const Tensor& x, const Tensor& weight, const Tensor& bias, at::IntArrayRef padding,
                            at::IntArrayRef dilation = 1) {
  return torch::conv2d(x, weight, bias, 1, padding, dilation).contiguous(kChannelsLast);
}

// The child `index` of a Sequential as its concrete module type.
template <typename Module>
const Module& child(const torch::nn::Sequential& block, std::size_t index) {
  const Module* module = block->ptr(index)->template as<Module>();
  if (module == nullptr) throw std::logic_error("Tmva4dInference: unexpected module in a TMVA4D block");
  return *module;
}

// Folds batch norm (running statistics) into the convolution before it:
// scale = γ / sqrt(σ² + eps), W' = W·scale per output channel, b' = (b − μ)·scale + β,
// computed in double so that the fold itself adds no rounding beyond the final cast.
template <typename BatchNorm>
std::pair<Tensor, Tensor> fold_batch_norm(const Tensor& weight, const Tensor& bias, const BatchNorm& norm) {
  const Tensor scale =
      norm.weight.to(torch::kDouble) / torch::sqrt(norm.running_var.to(torch::kDouble) + norm.options.eps());
  std::vector<std::int64_t> per_channel(static_cast<std::size_t>(weight.dim()), 1);
  per_channel[0] = -1;
  Tensor folded_weight = (weight.to(torch::kDouble) * scale.view(per_channel)).to(torch::kFloat);
  Tensor folded_bias =
      ((bias.to(torch::kDouble) - norm.running_mean.to(torch::kDouble)) * scale + norm.bias.to(torch::kDouble))
          .to(torch::kFloat);
  return {folded_weight, folded_bias};
}

// The network may change or go after the fold: every tensor kept is a copy, channels-last where
// it is a 4-D weight or map.
Tensor own_copy(const Tensor& t) {
  return t.detach().clone(t.dim() == 4 ? kChannelsLast : at::MemoryFormat::Contiguous);
}

template <std::size_t D>
std::array<std::int64_t, D> expanding(const torch::ExpandingArray<D>& values) {
  std::array<std::int64_t, D> out{};
  std::copy(values->begin(), values->end(), out.begin());
  return out;
}

// A Conv2d with the batch norm after it folded in (or a plain Conv2d), weights channels-last.
struct FoldedConv {
  Tensor weight, bias;
  std::array<std::int64_t, 2> padding{0, 0}, dilation{1, 1};

  Tensor operator()(const Tensor& x) const { return conv2d_channels_last(x, weight, bias, padding, dilation); }
  Tensor activated(const Tensor& x) const { return leaky_relu_in_place((*this)(x)); }
};

// `conv`'s geometry with the given weights.
FoldedConv conv_with(const torch::nn::Conv2dImpl& conv, const Tensor& weight, const Tensor& bias) {
  return {own_copy(weight), own_copy(bias), expanding<2>(c10::get<torch::ExpandingArray<2>>(conv.options.padding())),
          expanding<2>(conv.options.dilation())};
}

FoldedConv plain_conv(const torch::nn::Conv2dImpl& conv) { return conv_with(conv, conv.weight, conv.bias); }

// The ConvBlock (Conv2d, BatchNorm2d, LeakyReLU) starting at child `at` of `block`.
FoldedConv folded_conv_block(const torch::nn::Sequential& block, std::size_t at) {
  const auto& conv = child<torch::nn::Conv2dImpl>(block, at);
  const auto [weight, bias] = fold_batch_norm(conv.weight, conv.bias, child<torch::nn::BatchNorm2dImpl>(block, at + 1));
  return conv_with(conv, weight, bias);
}

// A sequence of `frames` frames, stacked time-major along the channels of one channels-last
// tensor (B, frames·C, H, W): a window of consecutive frames is then a channel range, and the
// output of one temporal layer is, unchanged, the input of the next.
struct Sequence {
  Tensor stacked;
  std::int64_t frames = 0;
};

// Conv3d(in → out, kernel 3, padding (tpad, 1, 1)) + BatchNorm3d + LeakyReLU. Output frame t sees
// input frames t − tpad … t − tpad + 2, i.e. channels [(t − tpad)·in, (t − tpad + 3)·in): a Conv2d
// with the kernel's three time taps stacked time-major, weights (out, 3·in, 3, 3). Where the
// window overhangs the sequence (tpad = 1 at its ends) the taps that would see the zero padding
// are dropped instead of padding the sequence.
// On a one-channel input (every variant's first layer) one Conv2d over all T input frames makes
// all output frames instead, its weights banded (output frame t's block holds the taps of frames
// t − tpad … t − tpad + 2, zeros elsewhere): T/3 times the few multiply-adds of such a layer, but no
// copied windows and no concatenated output, which cost more (measured).
struct TemporalConv {
  Tensor weight, bias;  // windows: (out, 3·in, 3, 3), (out); banded: (T_out·out, T, 3, 3), (T_out·out)
  std::int64_t in_channels = 0, time_padding = 0;
  bool banded = false;

  Sequence operator()(const Sequence& input) const {
    const std::int64_t out_frames = input.frames + 2 * time_padding - 2;
    if (banded) return {leaky_relu_in_place(conv2d_channels_last(input.stacked, weight, bias, 1)), out_frames};
    std::vector<Tensor> outputs;
    for (std::int64_t t = 0; t < out_frames; ++t) {
      const std::int64_t window_start = t - time_padding;
      const std::int64_t first = std::max<std::int64_t>(0, window_start);
      const std::int64_t count = std::min(input.frames, window_start + 3) - first;
      const Tensor window = input.stacked.narrow(1, first * in_channels, count * in_channels);
      const Tensor taps =
          count == 3 ? weight : weight.narrow(1, (first - window_start) * in_channels, count * in_channels);
      outputs.push_back(leaky_relu_in_place(conv2d_channels_last(window, taps, bias, 1)));
    }
    return {outputs.size() == 1 ? outputs.front() : torch::cat(outputs, 1), out_frames};
  }
};

// The Conv3dBlock (Conv3d, BatchNorm3d, LeakyReLU) number `index` of a Conv3dBlocks `block`, for
// an input of `frames` frames.
TemporalConv temporal_conv(const torch::nn::Sequential& block, std::size_t index, std::int64_t frames) {
  const auto& conv = child<torch::nn::Conv3dImpl>(block, 3 * index);
  const auto padding = expanding<3>(c10::get<torch::ExpandingArray<3>>(conv.options.padding()));
  if (expanding<3>(conv.options.kernel_size()) != std::array<std::int64_t, 3>{3, 3, 3} || padding[1] != 1 ||
      padding[2] != 1 || padding[0] > 1) {
    throw std::logic_error("Tmva4dInference: a TMVA4D Conv3d must have kernel 3 and padding (0 or 1, 1, 1)");
  }
  auto [weight, bias] = fold_batch_norm(conv.weight, conv.bias, child<torch::nn::BatchNorm3dImpl>(block, 3 * index + 1));
  const std::int64_t out = weight.size(0), in = weight.size(1), time_padding = padding[0];
  if (in > 1) {
    // (out, in, kt, kh, kw) → (out, kt, in, kh, kw) → (out, 3·in, kh, kw): channel kt·in + c.
    return {own_copy(weight.permute({0, 2, 1, 3, 4}).reshape({out, 3 * in, 3, 3})), bias, in, time_padding, false};
  }
  const std::int64_t out_frames = frames + 2 * time_padding - 2;
  Tensor banded = torch::zeros({out_frames * out, frames, 3, 3});
  for (std::int64_t t = 0; t < out_frames; ++t) {
    for (std::int64_t tap = 0; tap < 3; ++tap) {
      const std::int64_t frame = t - time_padding + tap;
      if (frame >= 0 && frame < frames) banded.narrow(0, t * out, out).select(1, frame).copy_(weight.select(2, tap).select(1, 0));
    }
  }
  return {own_copy(banded), bias.repeat({out_frames}), 1, time_padding, true};
}

// One ConvLSTM layer over a whole sequence, from h_0 = c_0 = 0 (the cell of tmva4d.hpp).
struct ConvLstmLayer {
  Tensor weight;        // (4h, in + h, 3, 3): gates i, f, g, o from [x_t, h_{t−1}]
  Tensor input_weight;  // (4h, in, 3, 3): the x_t part, all the first step needs since h_0 = 0
  Tensor bias;
  Tensor peephole_input, peephole_forget, peephole_output;  // W_ci, W_cf, W_co, (1, h, H, W)
  std::int64_t in_channels = 0;
  bool all_states = true;  // false: only the last hidden state is used (the ConvLSTM variant's last layer)

  // The hidden states h_1 … h_T, or h_T alone.
  Sequence operator()(const Sequence& input) const {
    std::vector<Tensor> states;
    Tensor h, c;
    for (std::int64_t t = 0; t < input.frames; ++t) {
      const Tensor x = input.stacked.narrow(1, t * in_channels, in_channels);
      Tensor gate_output;
      if (t == 0) {
        // c_0 = 0: i = σ(i), and c_1 = i ⊙ tanh(g) (the forget gate multiplies zero).
        const std::vector<Tensor> gates = conv2d_channels_last(x, input_weight, bias, 1).chunk(4, 1);
        c = gates[0].sigmoid_() * gates[2].tanh_();
        gate_output = gates[3];
      } else {
        const std::vector<Tensor> gates = conv2d_channels_last(torch::cat({x, h}, 1), weight, bias, 1).chunk(4, 1);
        const Tensor i = gates[0].addcmul_(peephole_input, c).sigmoid_();
        const Tensor f = gates[1].addcmul_(peephole_forget, c).sigmoid_();
        c = torch::addcmul(f * c, i, gates[2].tanh_());
        gate_output = gates[3];
      }
      h = gate_output.addcmul_(peephole_output, c).sigmoid_() * torch::tanh(c);
      if (all_states) states.push_back(h);
    }
    if (!all_states) return {h, 1};
    return {torch::cat(states, 1), input.frames};
  }
};

ConvLstmLayer conv_lstm_layer(const ConvLstmImpl& lstm, bool all_states) {
  ConvLstmLayer layer;
  const std::int64_t in = lstm.conv->weight.size(1) - lstm.hidden;
  layer.weight = own_copy(lstm.conv->weight);
  layer.input_weight = own_copy(lstm.conv->weight.narrow(1, 0, in));
  layer.bias = own_copy(lstm.conv->bias);
  layer.peephole_input = own_copy(lstm.W_ci);
  layer.peephole_forget = own_copy(lstm.W_cf);
  layer.peephole_output = own_copy(lstm.W_co);
  layer.in_channels = in;
  layer.all_states = all_states;
  return layer;
}

// CNN-1's ConvBlock on its single frame.
struct SingleFrameConv {
  FoldedConv conv;
  Sequence operator()(const Sequence& input) const { return {conv.activated(input.stacked), 1}; }
};

using TemporalLayer = std::variant<SingleFrameConv, TemporalConv, ConvLstmLayer>;

// Max of x and its neighbour one step further along `dim`, the last one against the zero
// padding: MaxPool2d(kernel 2, stride 1) along `dim` after one zero row or column at its end.
Tensor max_with_next_or_zero(const Tensor& x, std::int64_t dim) {
  const std::int64_t size = x.size(dim);
  Tensor out = torch::empty_like(x);
  Tensor inner = out.narrow(dim, 0, size - 1);
  torch::maximum_out(inner, x.narrow(dim, 0, size - 1), x.narrow(dim, 1, size - 1));
  Tensor last = out.narrow(dim, size - 1, 1);
  torch::clamp_min_out(last, x.narrow(dim, size - 1, 1), 0);
  return out;
}

// The first pooling to 128×128 (zero padding after the activation, then a one-axis max pool of
// kernel 2): the stride-2 axis as the maximum of its even and odd lines, the other axis by
// max_with_next_or_zero. Elementwise maxima of strided views compute no indices (LibTorch 1.13's
// CPU max_pool2d computes them even at inference) and need no padded copy: ~2.5x faster than
// pad + max_pool2d on channels-last. The later 2×2 pool stays torch::max_pool2d, whose
// channels-last kernel costs no more than the strided maxima would.
Tensor first_pool(const Tensor& x, RadarView view) {
  switch (view) {
    case RadarView::kEA: return x;
    case RadarView::kRA:
    case RadarView::kDA:  // 256×128: pool row pairs; one zero column on the right
      return max_with_next_or_zero(torch::maximum(x.slice(2, 0, x.size(2), 2), x.slice(2, 1, x.size(2), 2)), 3);
    case RadarView::kER:
    case RadarView::kED:  // 128×256: pool column pairs; one zero row at the bottom
      return max_with_next_or_zero(torch::maximum(x.slice(3, 0, x.size(3), 2), x.slice(3, 1, x.size(3), 2)), 2);
  }
  throw std::logic_error("first_pool: bad view");
}

struct ViewBranch {
  RadarView view = RadarView::kEA;
  std::vector<TemporalLayer> temporal;
  std::array<FoldedConv, 2> double_conv;
  FoldedConv latent;                // single_conv_block1_1x1 → x3
  std::array<FoldedConv, 4> aspp;   // 1×1, 3×3 dilations 6, 12, 18
  FoldedConv aspp_pooled;           // the global-average branch's plain 1×1 Conv2d
  FoldedConv head;                  // {v}_single_conv_block1_1x1

  // (B, 1, T, H, W) → {head(ASPP(x2)), x3}, each (B, f, 64, 64), channels-last.
  std::pair<Tensor, Tensor> operator()(const Tensor& input) const {
    Sequence sequence{input.reshape({input.size(0), input.size(2), input.size(3), input.size(4)}).contiguous(kChannelsLast),
                      input.size(2)};
    for (const TemporalLayer& layer : temporal) {
      sequence = std::visit([&](const auto& l) { return l(sequence); }, layer);
    }
    // Every temporal block ends on one frame (the ConvLSTM variant's on its last hidden state).
    const Tensor x = first_pool(sequence.stacked, view);
    const Tensor x2 = torch::max_pool2d(double_conv[1].activated(double_conv[0].activated(x)), 2, 2);
    const Tensor x3 = latent.activated(x2);
    // Global average → bilinear upsampling of one pixel (a constant map) → 1×1 conv: the conv of
    // the pooled pixel, broadcast.
    const Tensor pooled = aspp_pooled(x2.mean({2, 3}, /*keepdim=*/true))
                              .expand({-1, -1, x2.size(2), x2.size(3)})
                              .contiguous(kChannelsLast);  // or cat would fall back to NCHW
    const Tensor features =
        torch::cat({aspp[0].activated(x2), aspp[1].activated(x2), aspp[2].activated(x2), aspp[3].activated(x2), pooled}, 1);
    return {head.activated(features), x3};
  }
};

ViewBranch view_branch(const Tmva4dNetImpl& net, std::size_t v) {
  const EncodingBranch* const branches[] = {&net.ea_encoding_branch, &net.da_encoding_branch, &net.ed_encoding_branch,
                                            &net.er_encoding_branch, &net.ra_encoding_branch};
  const AsppBlock* const aspps[] = {&net.ea_aspp_block, &net.da_aspp_block, &net.ed_aspp_block, &net.er_aspp_block,
                                    &net.ra_aspp_block};
  const ConvBlock* const heads[] = {&net.ea_single_conv_block1_1x1, &net.da_single_conv_block1_1x1,
                                    &net.ed_single_conv_block1_1x1, &net.er_single_conv_block1_1x1,
                                    &net.ra_single_conv_block1_1x1};
  const EncodingBranchImpl& encoder = **branches[v];
  ViewBranch branch;
  branch.view = encoder.view;
  std::int64_t frames = net.variant().frames;  // entering the next temporal layer
  auto add_conv3d_blocks = [&](const Conv3dBlocks& blocks) {
    for (std::size_t i = 0; i < blocks->block->size() / 3; ++i) {
      TemporalConv conv = temporal_conv(blocks->block, i, frames);
      frames += 2 * conv.time_padding - 2;
      branch.temporal.emplace_back(std::move(conv));
    }
  };
  switch (encoder.temporal) {
    case TemporalKind::kConv2d:
      branch.temporal.emplace_back(SingleFrameConv{folded_conv_block(encoder.single_conv_block0->block, 0)});
      break;
    case TemporalKind::kConv3d: add_conv3d_blocks(encoder.conv3d_block1); break;
    case TemporalKind::kConvLstm:
      add_conv3d_blocks(encoder.conv3d_block1);
      branch.temporal.emplace_back(conv_lstm_layer(*encoder.convlstm1, /*all_states=*/true));
      branch.temporal.emplace_back(conv_lstm_layer(*encoder.convlstm2, /*all_states=*/false));
      break;
    case TemporalKind::kIntConvLstm:
      branch.temporal.emplace_back(conv_lstm_layer(*encoder.convlstm1, /*all_states=*/true));
      add_conv3d_blocks(encoder.conv3d_block1);
      branch.temporal.emplace_back(conv_lstm_layer(*encoder.convlstm2, /*all_states=*/true));
      add_conv3d_blocks(encoder.conv3d_block2);
      break;
  }
  branch.double_conv = {folded_conv_block(encoder.double_conv_block2->block, 0),
                        folded_conv_block(encoder.double_conv_block2->block, 3)};
  branch.latent = folded_conv_block(encoder.single_conv_block1_1x1->block, 0);
  const AsppBlockImpl& aspp = **aspps[v];
  branch.aspp = {folded_conv_block(aspp.single_conv_block1_1x1->block, 0),
                 folded_conv_block(aspp.single_conv_block1_3x3->block, 0),
                 folded_conv_block(aspp.single_conv_block2_3x3->block, 0),
                 folded_conv_block(aspp.single_conv_block3_3x3->block, 0)};
  branch.aspp_pooled = plain_conv(*aspp.conv1_1x1);
  branch.head = folded_conv_block((*heads[v])->block, 0);
  return branch;
}

}  // namespace

struct Tmva4dInference::Network {
  int frames = 0;
  std::vector<ViewBranch> views;  // EA, DA, ED, ER, RA
  FoldedConv fusion;              // ea_single_conv_block2_1x1 over the five latents → z
  // ea_upconv1, ConvTranspose2d(6f → f, 2, stride 2): every input pixel spreads into its own 2×2
  // output block, so it is a 1×1 conv to 4f channels (ordered di, dj, f) and a pixel shuffle, on
  // oneDNN, where LibTorch 1.13 runs the transposed conv on its slow im2col path (~2x faster).
  FoldedConv upconv;
  std::int64_t filters = 0;
  std::array<FoldedConv, 4> decoder;  // ea_double_conv_block1, ea_double_conv_block2
  FoldedConv final_conv;              // ea_final

  void check_input(const Tensor& x, RadarView view, std::int64_t batch) const {
    const auto [h, w] = view_size(view);
    if (x.defined() && x.dim() == 5 && x.size(0) == batch && x.size(1) == 1 && x.size(2) == frames &&
        x.size(3) == h && x.size(4) == w && x.scalar_type() == torch::kFloat && x.device().is_cpu()) {
      return;
    }
    std::ostringstream s;
    s << "Tmva4dInference: the " << view_prefix(view) << " input must be float CPU (B, 1, " << frames << ", " << h
      << ", " << w << ") with B = " << batch << ", got "
      << (x.defined() ? tensor_shape_text(x) + " " + std::string(c10::toString(x.scalar_type())) : "an undefined tensor");
    throw std::invalid_argument(s.str());
  }

  Tensor operator()(const std::array<const Tensor*, 5>& inputs) const {
    const std::int64_t batch = inputs[0]->defined() && inputs[0]->dim() > 0 ? inputs[0]->size(0) : -1;
    for (std::size_t v = 0; v < inputs.size(); ++v) check_input(*inputs[v], kRadarViews[v], batch);
    std::vector<Tensor> latents, features;
    for (std::size_t v = 0; v < views.size(); ++v) {
      auto [feature, latent] = views[v](*inputs[v]);
      features.push_back(std::move(feature));
      latents.push_back(std::move(latent));
    }
    const Tensor z = fusion.activated(torch::cat(latents, 1));
    // concat(y_EA, z, y_DA, y_ED, y_ER, y_RA)
    Tensor x = upconv(torch::cat({features[0], z, features[1], features[2], features[3], features[4]}, 1));
    const std::int64_t h = x.size(2), w = x.size(3);
    x = x.permute({0, 2, 3, 1})
            .reshape({batch, h, w, 2, 2, filters})
            .permute({0, 1, 3, 2, 4, 5})
            .reshape({batch, 2 * h, 2 * w, filters})
            .permute({0, 3, 1, 2});  // (B, f, 2H, 2W), channels-last
    for (const FoldedConv& conv : decoder) x = conv.activated(x);
    return final_conv(x).contiguous();
  }
};

Tmva4dInference::Tmva4dInference(const Tmva4dNetImpl& net) {
  torch::NoGradGuard no_grad;
  auto network = std::make_unique<Network>();
  network->frames = net.variant().frames;
  for (std::size_t v = 0; v < kRadarViews.size(); ++v) network->views.push_back(view_branch(net, v));
  network->fusion = folded_conv_block(net.ea_single_conv_block2_1x1->block, 0);
  const Tensor& up_weight = net.ea_upconv1->weight;  // (6f, f, 2, 2)
  network->filters = up_weight.size(1);
  network->upconv.weight =
      own_copy(up_weight.permute({2, 3, 1, 0}).reshape({4 * network->filters, up_weight.size(0), 1, 1}));
  network->upconv.bias = own_copy(net.ea_upconv1->bias.repeat({4}));
  network->decoder = {folded_conv_block(net.ea_double_conv_block1->block, 0),
                      folded_conv_block(net.ea_double_conv_block1->block, 3),
                      folded_conv_block(net.ea_double_conv_block2->block, 0),
                      folded_conv_block(net.ea_double_conv_block2->block, 3)};
  network->final_conv = plain_conv(*net.ea_final);
  network_ = std::move(network);
}

Tmva4dInference::~Tmva4dInference() = default;
Tmva4dInference::Tmva4dInference(Tmva4dInference&&) noexcept = default;
Tmva4dInference& Tmva4dInference::operator=(Tmva4dInference&&) noexcept = default;

Tensor Tmva4dInference::forward(const Tensor& ea, const Tensor& da, const Tensor& ed, const Tensor& er,
                                const Tensor& ra) const {
  c10::InferenceMode inference;
  return (*network_)({&ea, &da, &ed, &er, &ra});
}

Tensor Tmva4dInference::probabilities(const Tensor& ea, const Tensor& da, const Tensor& ed, const Tensor& er,
                                      const Tensor& ra) const {
  c10::InferenceMode inference;
  return torch::softmax((*network_)({&ea, &da, &ed, &er, &ra}), 1);
}

int set_inference_threads(int threads) {
  if (threads < 0) throw std::invalid_argument("set_inference_threads: threads must be >= 0");
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (at::get_num_threads() != threads) at::set_num_threads(threads);
  // Debian's LibTorch calls OpenBLAS for some GEMMs, and OpenBLAS (the pthread build) keeps its
  // own pool, one thread per core, spinning between calls; at::set_num_threads does not reach
  // it. Sized to the same count when the library is loaded (looked up, not linked: another BLAS
  // may stand behind LibTorch).
  using SetBlasThreads = void (*)(int);
  if (const auto set_blas_threads = reinterpret_cast<SetBlasThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
    set_blas_threads(threads);
  }
  static std::once_flag interop_once;
  std::call_once(interop_once, [threads] {
    try {
      at::set_num_interop_threads(threads);
    } catch (const c10::Error&) {
      // The pool was already started or sized (LibTorch allows it once): keep that one.
    }
  });
  return at::get_num_threads();
}

bool keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  return mallopt(M_MMAP_THRESHOLD, 1 << 30) == 1 && mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
#else
  return false;
#endif
}

}  // namespace radar4d::infer
