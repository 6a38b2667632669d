#include "infer/training/inference.hpp"

#include <torch/torch.h>

#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/dataset/npy.hpp"
#include "infer/model/checkpoint.hpp"
#include "infer/training/batch_tensors.hpp"
#include "infer/training/samples.hpp"
#include "infer/training/training_images.hpp"

namespace radar4d::infer {

InferResult infer_tmva4d(const InferRequest& request) {
  namespace fs = std::filesystem;
  if (request.batch_size < 1) throw UsageError("--batch: expected at least 1");
  if (request.out.empty()) throw UsageError("--out: an output folder is needed");
  const torch::Device device = start_run(request.run).device;
  LoadedCheckpoint checkpoint = load_checkpoint(request.checkpoint);
  const Dataset4dIndex dataset = open_dataset4d(request.dataset, /*require_annotations=*/false);
  const std::vector<SampleRef> samples = split_samples(dataset, request.split, checkpoint.net->variant().frames);
  const ViewNormalisation normalisation =
      normalisation_for(checkpoint.meta, request.checkpoint.string(), dataset, request.run.notice);
  checkpoint.net->to(device);

  std::error_code ec;
  for (const SampleRef& sample : samples) {
    fs::create_directories(request.out / sample.sequence, ec);
    if (ec) throw UsageError("cannot create " + (request.out / sample.sequence).string() + ": " + ec.message());
  }
  const std::vector<std::size_t> probability_shape = {2, kMaskSize, kMaskSize};
  const std::size_t pixels = static_cast<std::size_t>(kMaskSize) * kMaskSize;
  std::size_t done = 0;
  const double network_seconds = for_each_prediction(
      checkpoint.net, dataset, samples, make_batches(samples, request.batch_size), normalisation, /*with_masks=*/false,
      device, [&](const SampleBatch& batch, const torch::Tensor& logits) {
        const torch::Tensor probabilities = torch::softmax(logits, 1).contiguous();
        const float* values = probabilities.data_ptr<float>();
        for (std::size_t b = 0; b < batch.size(); ++b) {
          const SampleRef& sample = batch.samples[b];
          const std::string& frame = dataset.frames.at(sample.sequence).at(sample.last_frame);
          const float* background = values + b * 2 * pixels;
          const float* person = background + pixels;
          std::vector<std::uint8_t> mask(pixels);
          for (std::size_t i = 0; i < pixels; ++i) mask[i] = person[i] > background[i];
          const fs::path stem = request.out / sample.sequence / frame;
          write_npy(fs::path(stem.string() + ".probs.npy"), probability_shape, std::vector<float>(background, person + pixels));
          write_mask_png(fs::path(stem.string() + ".mask.png"), {kMaskSize, kMaskSize}, mask);
        }
        done += batch.size();
        if (request.run.progress) {
          request.run.progress({static_cast<std::int64_t>(done), static_cast<std::int64_t>(samples.size()), ""});
        }
      });
  InferResult result;
  result.frames = static_cast<std::int64_t>(samples.size());
  result.milliseconds_per_frame = 1000.0 * network_seconds / static_cast<double>(samples.size());
  return result;
}

}  // namespace radar4d::infer
