// The module side of infer/model/network_module.hpp: the torch networks behind the plain
// interface. Built into libradar4d_networks.so only.
#include "infer/model/checkpoint.hpp"
#include "infer/model/network_module.hpp"
#include "infer/model/tmva4d.hpp"
#include "infer/training/evaluation.hpp"
#include "infer/training/inference.hpp"
#include "infer/training/trainer.hpp"

namespace radar4d::infer {
namespace {

class TorchNetworkModule final : public NetworkModule {
 public:
  std::int64_t trainable_parameters(std::string_view variant, double width) const override {
    return infer::trainable_parameters(variant, width);
  }
  CheckpointSummary import_state_dict(const ImportRequest& request) const override { return import_checkpoint(request); }
  CheckpointSummary export_state_dict(const std::filesystem::path& checkpoint,
                                      const std::filesystem::path& out) const override {
    return export_checkpoint(checkpoint, out);
  }
  CheckpointSummary describe_checkpoint(const std::filesystem::path& checkpoint) const override {
    return summarize_checkpoint(checkpoint);
  }
  TrainResult train(const TrainRequest& request) const override { return train_tmva4d(request); }
  EvalResult evaluate(const EvalRequest& request) const override { return evaluate_tmva4d(request); }
  InferResult infer(const InferRequest& request) const override { return infer_tmva4d(request); }
  std::unique_ptr<FramePredictor> open_predictor(const std::filesystem::path& checkpoint,
                                                 const RunOptions& run) const override {
    return open_frame_predictor(checkpoint, run);
  }
};

}  // namespace
}  // namespace radar4d::infer

extern "C" __attribute__((visibility("default"))) const radar4d::infer::NetworkModule* radar4d_network_module() {
  static const radar4d::infer::TorchNetworkModule module;
  return &module;
}
