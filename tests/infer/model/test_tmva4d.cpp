// TMVA4D networks against shared/spec/tmva4d.md: the exact trainable parameter counts of all
// eight variants, the public code's state_dict names, the width multiplier, the initialisation,
// the ConvLSTM cell equations, forward shapes at width 1/8, and `radar4d models --json`.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "core/error.hpp"
#include "infer/model/tmva4d.hpp"
#include "infer/model/variants.hpp"
#include "tests/support/cli_support.hpp"

namespace radar4d::infer {
namespace {

// The spec's table ("Parameter counts", K = 2), width 1.
const std::vector<std::pair<std::string, std::int64_t>> kSpecCounts = {
    {"tmva4d-cnn-1", 5'498'370},
    {"tmva4d-cnn-3", 5'509'890},
    {"tmva4d-cnn-5", 7'723'650},
    {"tmva4d-cnn-7", 9'937'410},
    {"tmva4d-convlstm", 132'771'458},
    {"tmva4d-intconvlstm-light", 65'078'914},
    {"tmva4d-intconvlstm-medium", 97'729'986},
    {"tmva4d-intconvlstm-heavy", 132'039'938},
};

std::set<std::string> state_keys(const torch::nn::Module& net) {
  std::set<std::string> keys;
  for (const auto& p : net.named_parameters()) keys.insert(p.key());
  for (const auto& b : net.named_buffers()) keys.insert(b.key());
  return keys;
}

// Random inputs of the right shapes: (B, 1, T, H, W) per view.
std::vector<torch::Tensor> random_inputs(int frames, std::int64_t batch) {
  std::vector<torch::Tensor> inputs;
  for (RadarView view : kRadarViews) {
    const auto [h, w] = view_size(view);
    inputs.push_back(torch::rand({batch, 1, frames, h, w}));
  }
  return inputs;
}

class Tmva4dTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(2);
    torch::manual_seed(7);
  }
};

TEST_F(Tmva4dTest, VariantTableListsTheEightNamesInOrder) {
  const auto& variants = tmva4d_variants();
  ASSERT_EQ(variants.size(), kSpecCounts.size());
  for (std::size_t i = 0; i < variants.size(); ++i) {
    EXPECT_EQ(variants[i].name, kSpecCounts[i].first);
    EXPECT_EQ(variants[i].paper_parameters, kSpecCounts[i].second);
  }
  EXPECT_EQ(tmva4d_variant("tmva4d-cnn-1").frames, 1);
  EXPECT_EQ(tmva4d_variant("tmva4d-cnn-3").frames, 3);
  EXPECT_EQ(tmva4d_variant("tmva4d-cnn-7").frames, 7);
  EXPECT_EQ(tmva4d_variant("tmva4d-intconvlstm-medium").frames, 5);
  EXPECT_THROW(tmva4d_variant("tmva4d-cnn-9"), UsageError);
  EXPECT_THROW(Tmva4dNet(Tmva4dOptions{"tmvanet", 1.0}), UsageError);
}

// One network at a time: the recurrent ones hold ~0.5 GB of peepholes.
TEST_F(Tmva4dTest, TrainableParametersAtFullWidthEqualTheSpecTable) {
  for (const auto& [name, expected] : kSpecCounts) {
    EXPECT_EQ(trainable_parameters(name, 1.0), expected) << name;
  }
}

TEST_F(Tmva4dTest, Cnn5StateDictCarriesThePublicCodesNames) {
  Tmva4dNet net(Tmva4dOptions{"tmva4d-cnn-5", 1.0});
  const std::set<std::string> keys = state_keys(*net);
  for (const char* key : {
           "ea_encoding_branch.double_3dconv_block1.block.0.weight",
           "ea_encoding_branch.double_3dconv_block1.block.1.running_mean",
           "ea_encoding_branch.double_3dconv_block1.block.3.bias",
           "ra_encoding_branch.double_3dconv_block1.block.4.num_batches_tracked",
           "da_encoding_branch.double_conv_block2.block.0.weight",
           "ed_encoding_branch.double_conv_block2.block.4.running_var",
           "er_encoding_branch.single_conv_block1_1x1.block.0.weight",
           "er_encoding_branch.single_conv_block1_1x1.block.1.weight",
           "ea_aspp_block.conv1_1x1.bias",
           "ea_aspp_block.conv1_1x1.weight",
           "da_aspp_block.single_conv_block1_1x1.block.0.weight",
           "ed_aspp_block.single_conv_block1_3x3.block.1.bias",
           "er_aspp_block.single_conv_block2_3x3.block.0.weight",
           "ra_aspp_block.single_conv_block3_3x3.block.1.running_mean",
           "ra_single_conv_block1_1x1.block.0.weight",
           "ea_single_conv_block1_1x1.block.1.num_batches_tracked",
           "ea_single_conv_block2_1x1.block.0.weight",
           "ea_upconv1.weight",
           "ea_upconv1.bias",
           "ea_double_conv_block1.block.3.weight",
           "ea_double_conv_block2.block.4.running_var",
           "ea_upconv2.weight",
           "ea_upconv2.bias",
           "ea_final.weight",
           "ea_final.bias",
       }) {
    EXPECT_TRUE(keys.count(key)) << key;
  }
  // Every key lies under one of the spec's prefixes; LeakyReLU (index 2, 5) holds nothing.
  const std::vector<std::string> prefixes = {"_encoding_branch.double_3dconv_block1.block.",
                                             "_encoding_branch.double_conv_block2.block.",
                                             "_encoding_branch.single_conv_block1_1x1.block.",
                                             "_aspp_block.",
                                             "_single_conv_block1_1x1.block.",
                                             "_single_conv_block2_1x1.block.",
                                             "_upconv1.",
                                             "_double_conv_block1.block.",
                                             "_double_conv_block2.block.",
                                             "_upconv2.",
                                             "_final."};
  for (const std::string& key : keys) {
    const bool known = std::any_of(prefixes.begin(), prefixes.end(),
                                   [&](const std::string& p) { return key.find(p) == 2; });
    EXPECT_TRUE(known) << key;
    EXPECT_EQ(key.find(".block.2."), std::string::npos) << key;
    EXPECT_EQ(key.find(".block.5."), std::string::npos) << key;
  }
  // Count of tensors: per encoder 4 + 4 + 2 BN/conv layers → (2 + 5·BN) ...; check the total
  // against a hand count: conv layers hold 2 tensors, BatchNorm layers 5.
  // Encoder: 5 conv + 5 BN; ASPP: 5 conv + 4 BN; head 1x1: 1 + 1; per view 11 conv + 10 BN.
  // Shared: z 1 + 1, upconv1, upconv2, 2 double blocks 4 + 4, final.
  const std::size_t conv = 5 * 11 + 1 + 2 + 4 + 1, bn = 5 * 10 + 1 + 4;
  EXPECT_EQ(keys.size(), 2 * conv + 5 * bn);
}

TEST_F(Tmva4dTest, OtherVariantsUseTheDocumentedTemporalBlockNames) {
  auto keys_of = [](const std::string& variant) { return state_keys(*Tmva4dNet(Tmva4dOptions{variant, 0.125})); };
  EXPECT_TRUE(keys_of("tmva4d-cnn-1").count("ea_encoding_branch.single_conv_block0.block.0.weight"));
  EXPECT_TRUE(keys_of("tmva4d-cnn-3").count("da_encoding_branch.single_3dconv_block1.block.1.running_var"));
  EXPECT_TRUE(keys_of("tmva4d-cnn-7").count("ed_encoding_branch.triple_3dconv_block1.block.7.weight"));
  const auto lstm = keys_of("tmva4d-convlstm");
  for (const char* key : {"er_encoding_branch.double_3dconv_block1.block.3.weight", "er_encoding_branch.convlstm1.conv.weight",
                          "er_encoding_branch.convlstm2.conv.bias", "er_encoding_branch.convlstm2.W_ci",
                          "er_encoding_branch.convlstm1.W_cf", "er_encoding_branch.convlstm1.W_co"}) {
    EXPECT_TRUE(lstm.count(key)) << key;
  }
  const auto interleaved = keys_of("tmva4d-intconvlstm-light");
  for (const char* key : {"ra_encoding_branch.convlstm1.conv.weight", "ra_encoding_branch.single_3dconv_block1.block.0.weight",
                          "ra_encoding_branch.convlstm2.W_co", "ra_encoding_branch.single_3dconv_block2.block.1.running_mean"}) {
    EXPECT_TRUE(interleaved.count(key)) << key;
  }
}

TEST_F(Tmva4dTest, WidthScalesThe128FilterLayersAndTheLstmHiddenSize) {
  Tmva4dNet cnn(Tmva4dOptions{"tmva4d-cnn-5", 0.5});
  EXPECT_EQ(cnn->filters(), 64);
  EXPECT_EQ(cnn->ea_upconv1->weight.sizes(), (std::vector<std::int64_t>{6 * 64, 64, 2, 2}));
  EXPECT_EQ(cnn->ea_final->weight.sizes(), (std::vector<std::int64_t>{2, 64, 1, 1}));
  EXPECT_EQ(cnn->ea_single_conv_block1_1x1->block[0]->as<torch::nn::Conv2dImpl>()->weight.size(1), 5 * 64);

  Tmva4dNet light(Tmva4dOptions{"tmva4d-intconvlstm-light", 0.5});
  // ConvLSTM(1 → 32) at the RA view's full 256×128 input resolution.
  EXPECT_EQ(light->ra_encoding_branch->convlstm1->conv->weight.sizes(), (std::vector<std::int64_t>{4 * 32, 1 + 32, 3, 3}));
  EXPECT_EQ(light->ra_encoding_branch->convlstm1->W_ci.sizes(), (std::vector<std::int64_t>{1, 32, 256, 128}));
  EXPECT_EQ(light->ed_encoding_branch->convlstm2->W_co.sizes(), (std::vector<std::int64_t>{1, 32, 128, 256}));
  // The DoubleConvBlock after the temporal block takes h channels.
  EXPECT_EQ(light->ea_encoding_branch->double_conv_block2->block[0]->as<torch::nn::Conv2dImpl>()->weight.sizes(),
            (std::vector<std::int64_t>{64, 32, 3, 3}));

  EXPECT_EQ(scaled_channels(128, 0.125), 16);
  EXPECT_EQ(scaled_channels(96, 0.125), 12);
  EXPECT_EQ(scaled_channels(128, 1e-3), 1);
  EXPECT_THROW(scaled_channels(128, 0.0), UsageError);
  EXPECT_THROW(scaled_channels(128, -1.0), UsageError);
  EXPECT_THROW(scaled_channels(128, std::nan("")), UsageError);
  EXPECT_THROW(scaled_channels(128, 5.0), UsageError);
}

TEST_F(Tmva4dTest, Conv2dLayersAreXavierWithZeroBiasAndPeepholesStartAtZero) {
  Tmva4dNet net(Tmva4dOptions{"tmva4d-intconvlstm-light", 0.125});
  int conv2d = 0;
  for (const auto& module : net->modules(false)) {
    if (auto* conv = module->as<torch::nn::Conv2dImpl>()) {
      ++conv2d;
      EXPECT_EQ(conv->bias.abs().max().item<float>(), 0.0f);
      const auto& w = conv->weight;
      const double fan_in = static_cast<double>(w.size(1) * w.size(2) * w.size(3));
      const double fan_out = static_cast<double>(w.size(0) * w.size(2) * w.size(3));
      const double bound = std::sqrt(6.0 / (fan_in + fan_out));
      EXPECT_LE(w.abs().max().item<float>(), bound * (1 + 1e-6));
      EXPECT_GT(w.abs().max().item<float>(), 0.5 * bound);
    }
  }
  EXPECT_GT(conv2d, 50);
  EXPECT_EQ(net->ea_encoding_branch->convlstm1->W_ci.abs().max().item<float>(), 0.0f);
  // Not Conv2d: framework defaults (non-zero bias).
  EXPECT_GT(net->ea_upconv1->bias.abs().max().item<float>(), 0.0f);
}

// The cell against the spec's equations written out with plain tensor ops, peepholes non-zero.
TEST_F(Tmva4dTest, ConvLstmFollowsTheSpecEquations) {
  ConvLstm lstm(2, 3, 5, 4);
  {
    torch::NoGradGuard no_grad;
    lstm->W_ci.uniform_(-1, 1);
    lstm->W_cf.uniform_(-1, 1);
    lstm->W_co.uniform_(-1, 1);
  }
  const torch::Tensor x = torch::randn({2, 2, 3, 5, 4});
  const torch::Tensor out = lstm->forward(x);
  ASSERT_EQ(out.sizes(), (std::vector<std::int64_t>{2, 3, 3, 5, 4}));

  torch::Tensor h = torch::zeros({2, 3, 5, 4}), c = torch::zeros({2, 3, 5, 4});
  for (int t = 0; t < 3; ++t) {
    const torch::Tensor a = torch::conv2d(torch::cat({x.select(2, t), h}, 1), lstm->conv->weight, lstm->conv->bias, 1, 1);
    const torch::Tensor i = torch::sigmoid(a.slice(1, 0, 3) + lstm->W_ci * c);
    const torch::Tensor f = torch::sigmoid(a.slice(1, 3, 6) + lstm->W_cf * c);
    c = f * c + i * torch::tanh(a.slice(1, 6, 9));
    const torch::Tensor o = torch::sigmoid(a.slice(1, 9, 12) + lstm->W_co * c);
    h = o * torch::tanh(c);
    EXPECT_TRUE(torch::allclose(out.select(2, t), h, 1e-5, 1e-6)) << "t = " << t;
  }
}

// backward: also check that the unused ea_upconv2 gets no gradient (costly for the recurrent ones).
void expect_forward(const std::string& variant, std::int64_t batch, bool backward) {
  SCOPED_TRACE(variant);
  Tmva4dNet net(Tmva4dOptions{variant, 0.125});
  const auto in = random_inputs(net->variant().frames, batch);
  const torch::Tensor logits = net->forward(in[0], in[1], in[2], in[3], in[4]);
  EXPECT_EQ(logits.sizes(), (std::vector<std::int64_t>{batch, 2, 128, 128}));
  EXPECT_TRUE(torch::isfinite(logits).all().item<bool>());
  if (backward) {
    net->zero_grad();
    logits.sum().backward();
    EXPECT_TRUE(net->ea_upconv1->weight.grad().defined());
    EXPECT_TRUE(net->ea_encoding_branch->single_conv_block0->block[0]->as<torch::nn::Conv2dImpl>()->weight.grad().defined());
    EXPECT_FALSE(net->ea_upconv2->weight.grad().defined());
  }
  // Inference mode as well (BatchNorm on running statistics).
  net->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor eval_logits = net->forward(in[0], in[1], in[2], in[3], in[4]);
  EXPECT_EQ(eval_logits.sizes(), (std::vector<std::int64_t>{batch, 2, 128, 128}));
  EXPECT_TRUE(torch::isfinite(eval_logits).all().item<bool>());
}

TEST_F(Tmva4dTest, ForwardAtWidthOneEighthGivesFiniteEaLogitsCnn1) { expect_forward("tmva4d-cnn-1", 2, true); }
TEST_F(Tmva4dTest, ForwardAtWidthOneEighthGivesFiniteEaLogitsCnn3) { expect_forward("tmva4d-cnn-3", 2, false); }
TEST_F(Tmva4dTest, ForwardAtWidthOneEighthGivesFiniteEaLogitsIntConvLstmLight) {
  expect_forward("tmva4d-intconvlstm-light", 1, false);
}

// The spec's "make it an option": TMVA4D-ConvLSTM's 3D blocks with time padding 0 have the same
// parameters, hand the ConvLSTMs one frame instead of five, and so compute another function.
TEST_F(Tmva4dTest, ConvLstmTimePaddingIsAnOptionWithTheSameParameters) {
  Tmva4dNet padded(Tmva4dOptions{"tmva4d-convlstm", 0.0625, 2, 1});
  Tmva4dNet unpadded(Tmva4dOptions{"tmva4d-convlstm", 0.0625, 2, 0});
  EXPECT_EQ(padded->convlstm_time_padding(), 1);
  EXPECT_EQ(unpadded->convlstm_time_padding(), 0);
  EXPECT_EQ(count_trainable_parameters(*padded), count_trainable_parameters(*unpadded));
  EXPECT_EQ(state_keys(*padded), state_keys(*unpadded));
  {
    torch::NoGradGuard no_grad;
    auto source = padded->named_parameters();
    for (auto& p : unpadded->named_parameters()) p.value().copy_(source[p.key()]);
  }
  padded->eval();
  unpadded->eval();
  const std::vector<torch::Tensor> x = random_inputs(5, 1);
  torch::NoGradGuard no_grad;
  const torch::Tensor a = padded->forward(x[0], x[1], x[2], x[3], x[4]);
  const torch::Tensor b = unpadded->forward(x[0], x[1], x[2], x[3], x[4]);
  ASSERT_EQ(b.sizes(), (std::vector<std::int64_t>{1, 2, 128, 128}));
  EXPECT_TRUE(torch::isfinite(b).all().item<bool>());
  EXPECT_GT((a - b).abs().max().item<double>(), 1e-4);

  EXPECT_THROW(Tmva4dNet(Tmva4dOptions{"tmva4d-convlstm", 0.0625, 2, 2}), UsageError);
  EXPECT_THROW(Tmva4dNet(Tmva4dOptions{"tmva4d-cnn-5", 0.0625, 2, 0}), UsageError);
}

TEST_F(Tmva4dTest, ForwardRejectsWrongShapesNamingTheView) {
  Tmva4dNet net(Tmva4dOptions{"tmva4d-cnn-3", 0.125});
  auto in = random_inputs(3, 1);
  in[3] = torch::rand({1, 1, 3, 256, 128});  // ER must be 128×256
  try {
    net->forward(in[0], in[1], in[2], in[3], in[4]);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("er input must be (B, 1, 3, 128, 256)"), std::string::npos) << e.what();
  }
  auto five = random_inputs(5, 1);
  EXPECT_THROW(net->forward(five[0], five[1], five[2], five[3], five[4]), std::invalid_argument);
}

TEST(ModelsCli, JsonListsTheEightVariantsWithTheSpecCounts) {
  const radar4d::testing::CommandResult r = radar4d::testing::run_radar4d("models --json", 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json list = nlohmann::json::parse(r.out);
  ASSERT_TRUE(list.is_array());
  ASSERT_EQ(list.size(), kSpecCounts.size());
  const std::vector<int> frames = {1, 3, 5, 7, 5, 5, 5, 5};
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(list[i].at("name").get<std::string>(), kSpecCounts[i].first);
    EXPECT_EQ(list[i].at("frames").get<int>(), frames[i]);
    EXPECT_EQ(list[i].at("width").get<double>(), 1.0);
    EXPECT_EQ(list[i].at("parameters").get<std::int64_t>(), kSpecCounts[i].second);
    EXPECT_EQ(list[i].size(), 4u);
  }
}

TEST(ModelsCli, TableAndWidthOption) {
  const auto r = radar4d::testing::run_radar4d("models --width 0.125");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tmva4d-intconvlstm-heavy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("parameters"), std::string::npos);
  const auto bad = radar4d::testing::run_radar4d("models --width 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("radar4d: error: "), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace radar4d::infer
