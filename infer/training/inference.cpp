#include "infer/training/inference.hpp"

#include <torch/torch.h>

#include <deque>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/dataset/npy.hpp"
#include "infer/heatmap/heatmaps.hpp"
#include "infer/metrics/decision_threshold.hpp"
#include "infer/model/checkpoint.hpp"
#include "infer/model/inference_net.hpp"
#include "infer/training/batch_tensors.hpp"
#include "infer/training/samples.hpp"
#include "infer/training/training_images.hpp"

namespace radar4d::infer {
namespace {

std::size_t cells(GridShape shape) { return static_cast<std::size_t>(shape.rows) * static_cast<std::size_t>(shape.cols); }

// The masks of one sample from its softmax (background plane, then person): infer's rules, the
// argmax one (person where softmax(person) > softmax(background)) and the decision one (the
// person threshold when there is one, else argmax).
FramePrediction prediction_of(const float* softmax, std::optional<double> person_threshold) {
  const std::size_t pixels = static_cast<std::size_t>(kMaskSize) * kMaskSize;
  const float* background = softmax;
  const float* person = background + pixels;
  FramePrediction prediction;
  prediction.argmax_mask.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i) prediction.argmax_mask[i] = person[i] > background[i];
  prediction.mask = person_threshold ? person_mask_at(std::span(person, pixels), *person_threshold) : prediction.argmax_mask;
  return prediction;
}

class CheckpointFramePredictor final : public FramePredictor {
 public:
  CheckpointFramePredictor(const std::filesystem::path& file, const RunOptions& run)
      : device_(start_run(run).device), checkpoint_(load_checkpoint(file)) {
    if (!checkpoint_.meta.contains("normalisation")) {
      throw InputError(file.string(), 0,
                       "records no normalisation (imported from PyTorch?): frame-by-frame prediction needs the "
                       "training set's view statistics; run `radar4d infer` on a dataset instead");
    }
    normalisation_ = normalisation_from_json(checkpoint_.meta.at("normalisation"), file.string());
    person_threshold_ = person_threshold_of(checkpoint_.meta, file.string());
    frames_ = checkpoint_.net->variant().frames;
    checkpoint_.net->eval();
    checkpoint_.net->to(device_);
    // On the CPU the batch-norm-folded copy, as for_each_prediction uses.
    if (device_.is_cpu()) folded_.emplace(*checkpoint_.net);
    for (View view : kViews) {
      const std::size_t v = static_cast<std::size_t>(view);
      batch_.shapes[v] = network_shape(view);
      batch_.views[v].resize(static_cast<std::size_t>(frames_) * cells(batch_.shapes[v]));
    }
    batch_.frames = frames_;
    batch_.samples.resize(1);  // one sample: the newest frame
  }

  int frames() const override { return frames_; }
  std::optional<double> person_threshold() const override { return person_threshold_; }
  bool ready() const override { return static_cast<int>(window_.size()) == frames_; }

  void push(const HeatmapSet& views) override {
    std::array<std::vector<float>, 5> planes;
    for (View view : kViews) {
      const std::size_t v = static_cast<std::size_t>(view);
      const Grid& grid = views[view];
      const GridShape shape = network_shape(view);
      if (grid.rows != shape.rows || grid.cols != shape.cols ||
          grid.values.size() != static_cast<std::size_t>(shape.rows) * static_cast<std::size_t>(shape.cols)) {
        throw std::invalid_argument("FramePredictor::push: the " + std::string(short_name(view)) +
                                    " view is not the network's size");
      }
      planes[v].resize(grid.values.size());
      for (std::size_t i = 0; i < grid.values.size(); ++i) planes[v][i] = normalised(grid.values[i], normalisation_.by_view[v]);
    }
    if (ready()) window_.pop_front();
    window_.push_back(std::move(planes));
  }

  FramePrediction predict() override {
    if (!ready()) throw std::logic_error("FramePredictor::predict: fewer than T frames pushed");
    for (View view : kViews) {
      const std::size_t v = static_cast<std::size_t>(view);
      const std::size_t plane = cells(batch_.shapes[v]);
      for (std::size_t t = 0; t < window_.size(); ++t) {
        std::copy(window_[t][v].begin(), window_[t][v].end(), batch_.views[v].begin() + static_cast<std::ptrdiff_t>(t * plane));
      }
    }
    torch::NoGradGuard no_grad;
    const std::array<torch::Tensor, 5> inputs = network_inputs(batch_, device_);
    const torch::Tensor logits = folded_ ? folded_->forward(inputs[0], inputs[1], inputs[2], inputs[3], inputs[4])
                                         : forward(checkpoint_.net, inputs).to(torch::kCPU);
    const torch::Tensor probabilities = torch::softmax(logits, 1).contiguous();
    return prediction_of(probabilities.data_ptr<float>(), person_threshold_);
  }

 private:
  torch::Device device_;
  LoadedCheckpoint checkpoint_;
  ViewNormalisation normalisation_;
  std::optional<double> person_threshold_;
  int frames_ = 0;
  std::optional<Tmva4dInference> folded_;
  std::deque<std::array<std::vector<float>, 5>> window_;  // oldest first, by View
  SampleBatch batch_;
};

}  // namespace

std::unique_ptr<FramePredictor> open_frame_predictor(const std::filesystem::path& checkpoint, const RunOptions& run) {
  return std::make_unique<CheckpointFramePredictor>(checkpoint, run);
}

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
  if (request.person_threshold && !is_person_threshold(*request.person_threshold)) {
    throw UsageError("--threshold: expected a person probability strictly between 0 and 1");
  }
  const std::optional<double> checkpoint_threshold = person_threshold_of(checkpoint.meta, request.checkpoint.string());
  const std::optional<double> person_threshold =
      request.person_threshold ? request.person_threshold : request.argmax_only ? std::nullopt : checkpoint_threshold;
  checkpoint.net->to(device);

  // Predictions go to a staging folder inside OUT and move into place once every one is written,
  // so a bad frame part-way leaves no partial output (and OUT only if it was there before).
  std::error_code ec;
  const bool made_out = !fs::exists(request.out, ec);
  const fs::path staging = request.out / ".radar4d-infer-partial";
  fs::remove_all(staging, ec);
  struct StagingCleanup {
    const fs::path& staging;
    const fs::path& out;
    bool made_out;
    ~StagingCleanup() {
      std::error_code ignored;
      fs::remove_all(staging, ignored);
      if (made_out && fs::is_empty(out, ignored)) fs::remove(out, ignored);
    }
  } cleanup{staging, request.out, made_out};
  for (const SampleRef& sample : samples) {
    fs::create_directories(staging / sample.sequence, ec);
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
          const float* softmax = values + b * 2 * pixels;
          const fs::path stem = staging / sample.sequence / frame;
          write_npy(fs::path(stem.string() + ".probs.npy"), probability_shape, std::vector<float>(softmax, softmax + 2 * pixels));
          write_mask_png(fs::path(stem.string() + ".mask.png"), {kMaskSize, kMaskSize},
                         prediction_of(softmax, person_threshold).mask);
        }
        done += batch.size();
        if (request.run.progress) {
          request.run.progress({static_cast<std::int64_t>(done), static_cast<std::int64_t>(samples.size()), ""});
        }
      });
  for (const auto& sequence : fs::directory_iterator(staging)) {
    const fs::path target = request.out / sequence.path().filename();
    fs::create_directories(target, ec);
    if (ec) throw UsageError("cannot create " + target.string() + ": " + ec.message());
    for (const auto& file : fs::directory_iterator(sequence.path())) fs::rename(file.path(), target / file.path().filename());
  }
  cleanup.made_out = false;
  InferResult result;
  result.frames = static_cast<std::int64_t>(samples.size());
  result.milliseconds_per_frame = 1000.0 * network_seconds / static_cast<double>(samples.size());
  return result;
}

}  // namespace radar4d::infer
