// Tmva4dInference (infer/model/inference_net.hpp) computes Tmva4dNet's eval-mode function: all
// eight variants at small widths and CNN-5 at full width, with random weights, random conv
// biases, random batch-norm statistics and affine terms, and non-zero peepholes, so that every
// term of every fold moves the output far beyond the tolerance.
#include <gtest/gtest.h>

#include <c10/core/InferenceMode.h>

#include <string>
#include <vector>

#include "infer/model/inference_net.hpp"
#include "infer/model/tmva4d.hpp"
#include "infer/model/variants.hpp"

namespace radar4d::infer {
namespace {

constexpr double kTolerance = 1e-4;

// Every term a fold or a rewrite could get wrong set away from its initial value (the network
// starts with zero conv biases, unit BN statistics and zero peepholes).
void randomise(Tmva4dNetImpl& net) {
  torch::NoGradGuard no_grad;
  for (const auto& module : net.modules(/*include_self=*/false)) {
    auto randomise_bias = [](torch::Tensor& bias) { bias.uniform_(-0.2, 0.2); };
    auto randomise_norm = [](auto& norm) {
      norm.weight.uniform_(0.5, 1.5);
      norm.bias.uniform_(-0.3, 0.3);
      norm.running_mean.uniform_(-0.3, 0.3);
      norm.running_var.uniform_(0.5, 2.0);
    };
    if (auto* conv = module->as<torch::nn::Conv2dImpl>()) randomise_bias(conv->bias);
    if (auto* conv = module->as<torch::nn::Conv3dImpl>()) randomise_bias(conv->bias);
    if (auto* conv = module->as<torch::nn::ConvTranspose2dImpl>()) randomise_bias(conv->bias);
    if (auto* norm = module->as<torch::nn::BatchNorm2dImpl>()) randomise_norm(*norm);
    if (auto* norm = module->as<torch::nn::BatchNorm3dImpl>()) randomise_norm(*norm);
    if (auto* lstm = module->as<ConvLstmImpl>()) {
      for (torch::Tensor* peephole : {&lstm->W_ci, &lstm->W_cf, &lstm->W_co}) peephole->uniform_(-0.5, 0.5);
    }
  }
}

std::vector<torch::Tensor> random_inputs(int frames, std::int64_t batch) {
  std::vector<torch::Tensor> inputs;
  for (RadarView view : kRadarViews) {
    const auto [h, w] = view_size(view);
    inputs.push_back(torch::rand({batch, 1, frames, h, w}));
  }
  return inputs;
}

torch::Tensor reference_forward(Tmva4dNetImpl& net, const std::vector<torch::Tensor>& in) {
  torch::NoGradGuard no_grad;
  net.eval();
  return net.forward(in[0], in[1], in[2], in[3], in[4]);
}

torch::Tensor fast_forward(const Tmva4dInference& fast, const std::vector<torch::Tensor>& in) {
  return fast.forward(in[0], in[1], in[2], in[3], in[4]);
}

double max_abs_difference(const torch::Tensor& a, const torch::Tensor& b) {
  c10::InferenceMode inference;
  return (a - b).abs().max().item<double>();
}

class InferenceNetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    set_inference_threads(2);
    torch::manual_seed(11);
  }

  // Builds `variant` at `width`, randomised; checks fast == reference on random inputs.
  void expect_same_function(const std::string& variant, double width, std::int64_t batch,
                            std::int64_t convlstm_time_padding = 1) {
    Tmva4dNet net(Tmva4dOptions{variant, width, 2, convlstm_time_padding});
    randomise(*net);
    const Tmva4dInference fast(*net);
    const std::vector<torch::Tensor> inputs = random_inputs(net->variant().frames, batch);
    const torch::Tensor expected = reference_forward(*net, inputs);
    const torch::Tensor actual = fast_forward(fast, inputs);
    ASSERT_EQ(actual.sizes(), expected.sizes()) << variant;
    EXPECT_TRUE(actual.is_contiguous()) << variant;
    const double scale = expected.abs().max().item<double>();
    const double difference = max_abs_difference(actual, expected);
    EXPECT_LE(difference, kTolerance) << variant << " width " << width << " (max |logit| " << scale << ")";
    // Logits of order one: the tolerance is a tight relative bound, and the output is not trivial.
    EXPECT_GT(scale, 0.05) << variant;
    EXPECT_LT(scale, 100.0) << variant;
    std::printf("  %-26s width %-6g batch %ld: max |fast - reference| = %.2e (max |logit| %.3g)\n", variant.c_str(),
                width, static_cast<long>(batch), difference, scale);
  }
};

TEST_F(InferenceNetTest, ConvolutionalVariantsComputeTheNetworksFunction) {
  for (const char* variant : {"tmva4d-cnn-1", "tmva4d-cnn-3", "tmva4d-cnn-5", "tmva4d-cnn-7"}) {
    expect_same_function(variant, 0.125, 2);
  }
}

// The peepholes are (1, h, H, W) per layer at the views' full resolution: batch 1, width 1/16.
TEST_F(InferenceNetTest, RecurrentVariantsComputeTheNetworksFunction) {
  for (const char* variant : {"tmva4d-convlstm", "tmva4d-intconvlstm-light", "tmva4d-intconvlstm-medium",
                              "tmva4d-intconvlstm-heavy"}) {
    expect_same_function(variant, 0.0625, 1);
  }
}

// TMVA4D-ConvLSTM with time padding 0: its 3D blocks shorten T = 5 to 1 before the ConvLSTMs.
TEST_F(InferenceNetTest, ConvLstmWithoutTimePaddingComputesTheNetworksFunction) {
  expect_same_function("tmva4d-convlstm", 0.0625, 1, /*convlstm_time_padding=*/0);
}

TEST_F(InferenceNetTest, FullWidthCnn5ComputesTheNetworksFunction) { expect_same_function("tmva4d-cnn-5", 1.0, 1); }

// The comparison above is sharp enough to see a fold that forgets one term of one batch-norm
// layer, i.e. computes the network with that term at its neutral value (β = 0, γ = 1, μ = 0,
// σ² = 1): tried on the first layer a fold touches (an encoder's first Conv3d), whose effect has
// the whole network to fade through.
TEST_F(InferenceNetTest, AFoldMissingOneBatchNormTermIsSeen) {
  Tmva4dNet net(Tmva4dOptions{"tmva4d-cnn-5", 0.125});
  randomise(*net);
  const std::vector<torch::Tensor> inputs = random_inputs(5, 1);
  const Tmva4dInference fast(*net);
  auto& norm = *net->ra_encoding_branch->conv3d_block1->block->ptr(1)->as<torch::nn::BatchNorm3dImpl>();
  const struct {
    const char* name;
    torch::Tensor* term;
    double neutral;
  } terms[] = {{"beta", &norm.bias, 0.0},
               {"gamma", &norm.weight, 1.0},
               {"running_mean", &norm.running_mean, 0.0},
               {"running_var", &norm.running_var, 1.0}};
  for (const auto& [name, term, neutral] : terms) {
    torch::NoGradGuard no_grad;
    const torch::Tensor trained = term->clone();
    term->fill_(neutral);
    const double difference = max_abs_difference(fast_forward(fast, inputs), reference_forward(*net, inputs));
    EXPECT_GT(difference, 10 * kTolerance) << name;
    std::printf("  BN %-12s set to %g: max |fast - reference| = %.2e\n", name, neutral, difference);
    term->copy_(trained);
  }
}

// Tmva4dInference keeps copies: zeroing every parameter of the network afterwards (plain convs,
// ConvLSTM gates and peepholes included) leaves its output as it was.
TEST_F(InferenceNetTest, TheFastNetOwnsItsWeights) {
  Tmva4dNet net(Tmva4dOptions{"tmva4d-convlstm", 0.0625});
  randomise(*net);
  const Tmva4dInference fast(*net);
  const std::vector<torch::Tensor> inputs = random_inputs(5, 1);
  const torch::Tensor before = fast_forward(fast, inputs);
  {
    torch::NoGradGuard no_grad;
    for (torch::Tensor& p : net->parameters()) p.zero_();
  }
  EXPECT_TRUE(torch::equal(fast_forward(fast, inputs), before));
}

TEST_F(InferenceNetTest, ProbabilitiesAreTheSoftmaxOverClasses) {
  Tmva4dNet net(Tmva4dOptions{"tmva4d-cnn-3", 0.0625});
  randomise(*net);
  const Tmva4dInference fast(*net);
  const std::vector<torch::Tensor> in = random_inputs(3, 1);
  const torch::Tensor p = fast.probabilities(in[0], in[1], in[2], in[3], in[4]);
  const torch::Tensor expected = torch::softmax(fast_forward(fast, in), 1);
  EXPECT_LE(max_abs_difference(p, expected), 1e-7);
  EXPECT_LE(max_abs_difference(p.sum(1), torch::ones({1, 128, 128})), 1e-6);
}

TEST_F(InferenceNetTest, WrongInputShapeNamesTheView) {
  Tmva4dNet net(Tmva4dOptions{"tmva4d-cnn-1", 0.0625});
  const Tmva4dInference fast(*net);
  std::vector<torch::Tensor> in = random_inputs(1, 1);
  in[3] = torch::rand({1, 1, 1, 256, 128});  // ER must be 128×256
  try {
    fast_forward(fast, in);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the er input"), std::string::npos) << e.what();
  }
  in = random_inputs(5, 1);  // CNN-1 takes one frame
  EXPECT_THROW(fast_forward(fast, in), std::invalid_argument);
}

TEST_F(InferenceNetTest, InferenceThreadsAreSetAndStaySet) {
  EXPECT_EQ(set_inference_threads(1), 1);
  EXPECT_EQ(set_inference_threads(2), 2);
  EXPECT_EQ(set_inference_threads(2), 2);  // the inter-op pool is sized once; a second call is fine
  EXPECT_GE(set_inference_threads(0), 1);
  EXPECT_THROW(set_inference_threads(-1), std::invalid_argument);
  set_inference_threads(2);
}

}  // namespace
}  // namespace radar4d::infer
