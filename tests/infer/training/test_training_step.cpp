// Between batches and the network (infer/training/batch_tensors.hpp): the view mapping between
// the two enum orders, the input shapes, argmax labels, the device check, and that a few
// training steps on one fixed batch lower its loss.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "infer/model/losses.hpp"
#include "infer/training/batch_tensors.hpp"

namespace radar4d::infer {
namespace {

TEST(BatchTensors, NetworkInputsFollowTheForwardArgumentOrder) {
  EXPECT_EQ(dataset_view(RadarView::kEA), View::kElevationAzimuth);
  EXPECT_EQ(dataset_view(RadarView::kDA), View::kDopplerAzimuth);
  EXPECT_EQ(dataset_view(RadarView::kED), View::kElevationDoppler);
  EXPECT_EQ(dataset_view(RadarView::kER), View::kElevationRange);
  EXPECT_EQ(dataset_view(RadarView::kRA), View::kRangeAzimuth);

  // Each view filled with its View index, so a swapped input shows.
  SampleBatch batch;
  batch.frames = 3;
  batch.samples = {{"s", 2}, {"s", 3}};
  for (View view : kViews) {
    const std::size_t v = static_cast<std::size_t>(view);
    batch.shapes[v] = network_shape(view);
    batch.views[v].assign(2 * 3 * static_cast<std::size_t>(batch.shapes[v].rows) * batch.shapes[v].cols, static_cast<float>(v));
  }
  batch.masks.assign(2 * 128 * 128, 0);
  batch.masks[5] = 1;
  const auto inputs = network_inputs(batch, torch::kCPU);
  for (std::size_t i = 0; i < kRadarViews.size(); ++i) {
    const auto size = view_size(kRadarViews[i]);
    EXPECT_EQ(inputs[i].sizes(), (std::vector<std::int64_t>{2, 1, 3, size[0], size[1]})) << view_prefix(kRadarViews[i]);
    EXPECT_EQ(inputs[i].max().item<float>(), static_cast<float>(dataset_view(kRadarViews[i])));
  }
  const torch::Tensor targets = mask_targets(batch, torch::kCPU);
  EXPECT_EQ(targets.sizes(), (std::vector<std::int64_t>{2, 128, 128}));
  EXPECT_EQ(targets.dtype(), torch::kInt64);
  EXPECT_EQ(targets.sum().item<std::int64_t>(), 1);
  EXPECT_EQ(targets[0][0][5].item<std::int64_t>(), 1);
}

TEST(BatchTensors, PredictedLabelsAreTheArgmaxOverClasses) {
  torch::Tensor logits = torch::zeros({1, 2, 1, 3});
  logits[0][1][0][1] = 2.0;
  logits[0][0][0][2] = 1.0;
  EXPECT_EQ(predicted_labels(logits), (std::vector<std::uint8_t>{0, 1, 0}));
}

TEST(BatchTensors, DeviceNamesAreChecked) {
  EXPECT_EQ(select_device("cpu"), torch::Device(torch::kCPU));
  EXPECT_THROW(select_device("gpu"), UsageError);
  if (!torch::cuda::is_available()) {
    try {
      select_device("cuda");
      FAIL() << "expected a UsageError";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("no CUDA"), std::string::npos) << e.what();
    }
  }
}

TEST(TrainingStep, AFewAdamStepsOnOneFixedBatchLowerItsLoss) {
  torch::set_num_threads(1);
  torch::manual_seed(3);
  Tmva4dNet net(Tmva4dOptions{"tmva4d-cnn-1", 0.0625, 2});
  net->train();
  std::array<torch::Tensor, 5> inputs;
  for (std::size_t i = 0; i < kRadarViews.size(); ++i) {
    const auto size = view_size(kRadarViews[i]);
    inputs[i] = torch::rand({2, 1, 1, size[0], size[1]});
  }
  torch::Tensor target = torch::zeros({2, 128, 128}, torch::kInt64);
  target.index_put_({torch::indexing::Slice(), torch::indexing::Slice(40, 60), torch::indexing::Slice(50, 70)}, 1);
  const torch::Tensor weights = torch::tensor({0.05f, 0.95f});
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(1e-3));
  std::vector<double> losses;
  for (int step = 0; step < 6; ++step) {
    optimizer.zero_grad();
    const torch::Tensor loss = segmentation_loss(LossKind::kWceW10Sdice, forward(net, inputs), target, weights);
    loss.backward();
    optimizer.step();
    losses.push_back(loss.item<double>());
  }
  EXPECT_LT(losses.back(), 0.9 * losses.front()) << "first " << losses.front() << ", last " << losses.back();
}

}  // namespace
}  // namespace radar4d::infer
