// The TMVA4D networks as a module loaded at run time: libradar4d_networks.so, built beside the
// radar4d binary (installed as PREFIX/lib/radar4d/libradar4d_networks.so). LibTorch takes about 1.2 s to initialise its operator registry when a program
// starts (measured here on an empty main linked against libtorch_cpu), which every command would
// otherwise pay, `radar4d --help` included. Commands that need a network call network_module();
// nothing else loads torch.
//
// The interface is plain C++ without torch types (the requests below); the module is built with
// the same compiler and standard library as the binary, in the same build, so standard types and
// exceptions (radar4d::InputError for bad input, radar4d::UsageError for bad options) cross it.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace radar4d::infer {

struct HeatmapSet;  // infer/heatmap/heatmaps.hpp

// What a checkpoint holds besides its tensors (infer/model/checkpoint.hpp has the format).
struct CheckpointSummary {
  std::string variant;          // e.g. "tmva4d-cnn-5"
  double width = 1.0;
  int frames = 0;               // T
  std::int64_t parameters = 0;  // trainable
  std::int64_t tensors = 0;     // entries of the state_dict (parameters and buffers)
  nlohmann::json meta;          // the checkpoint's metadata (normalisation, training), as stored
};

struct ImportRequest {
  std::filesystem::path state_dict;  // written by Python's torch.save
  std::string variant;
  double width = 1.0;
  std::filesystem::path out;         // the native checkpoint
  int convlstm_time_padding = 1;     // tmva4d-convlstm only (infer/model/tmva4d.hpp)
};

// How training mirrors samples (tmva4d.md, "Training").
enum class FlipMode {
  kPhysical,   // azimuth flip: azimuth axis of EA, RA, DA and mask columns; elevation flip: elevation axis of EA, ER, ED and mask rows
  kReference,  // the public code: rows and columns of every view and of the mask
  kNone,
};

// "physical", "reference", "none" (the CLI's --flips).
inline std::string_view to_string(FlipMode mode) {
  switch (mode) {
    case FlipMode::kPhysical: return "physical";
    case FlipMode::kReference: return "reference";
    case FlipMode::kNone: return "none";
  }
  return "?";
}
inline std::optional<FlipMode> flip_mode_from_string(std::string_view name) {
  for (FlipMode mode : {FlipMode::kPhysical, FlipMode::kReference, FlipMode::kNone}) {
    if (to_string(mode) == name) return mode;
  }
  return std::nullopt;
}

// One report of a long run, for the CLI's progress bar.
struct ProgressReport {
  std::int64_t done = 0;
  std::int64_t total = 0;
  std::string status;  // e.g. "loss 0.4312 · val dice 0.61"
};
using ProgressCallback = std::function<void(const ProgressReport&)>;
// A message worth a log line that is not an error (e.g. "no Validation sequence: validating on
// Train"); the CLI logs it as a warning.
using NoticeCallback = std::function<void(const std::string&)>;

// Where and how a long run (train, eval, infer) computes, and how it reports.
struct RunOptions {
  int threads = 0;             // LibTorch threads; 0 = the machine's cores
  std::string device = "cpu";  // cpu or cuda
  ProgressCallback progress;
  NoticeCallback notice;
};

struct TrainRequest {
  std::filesystem::path dataset;     // a Dataset4d folder (or the folder holding it)
  std::string variant = "tmva4d-cnn-5";
  double width = 1.0;
  int convlstm_time_padding = 1;     // tmva4d-convlstm only (infer/model/tmva4d.hpp)
  std::filesystem::path run_dir;
  std::string loss = "wce_w10sdice";  // wce, sdice, wce_w10sdice
  int epochs = 36;
  int batch_size = 6;
  double learning_rate = 1e-4;
  double lr_decay = 0.9;             // factor applied every lr_decay_epochs
  int lr_decay_epochs = 2;
  int frames = 0;                    // T; 0 = the variant's
  std::string realization;           // empty = the dataset's; otherwise must equal it
  FlipMode flips = FlipMode::kPhysical;
  std::int64_t validation_every_steps = 0;  // 0 = once per epoch
  std::int64_t max_steps = 0;        // 0 = epochs × steps per epoch
  bool resume = false;               // continue the run in run_dir from its last checkpoint
  std::uint64_t seed = 1;
  RunOptions run;
};

struct TrainResult {
  std::filesystem::path best_checkpoint;  // by validation mean Dice
  std::filesystem::path last_checkpoint;
  std::int64_t steps = 0;
  double best_mean_dice = 0.0;
  nlohmann::json summary;                 // what train prints and writes to run_dir/summary.json
};

struct EvalRequest {
  std::filesystem::path dataset;
  std::filesystem::path checkpoint;
  std::string split = "Test";        // Train, Validation, Test or all
  std::vector<std::string> by;       // scene tags to break the metrics down by
  std::filesystem::path metrics_out; // metrics.json; empty = none
  int batch_size = 4;
  // The person decision threshold the "decision" metrics use: this when set, else the
  // checkpoint's (infer/model/checkpoint.hpp) unless argmax_only; with neither there are no
  // "decision" metrics.
  std::optional<double> person_threshold;
  bool argmax_only = false;
  // When set, the threshold of person_threshold_grid() with the best person Dice on the split is
  // written with the checkpoint's tensors and metadata to this file (a new checkpoint).
  std::filesystem::path choose_threshold_out;
  RunOptions run;
};

struct EvalResult {
  nlohmann::json metrics;  // {"person": {dice, iou, precision, recall}, "background": {...}, "frames": N, "by": {...}}
};

struct InferRequest {
  std::filesystem::path dataset;     // a Dataset4d folder; the CLI projects other inputs into one first
  std::filesystem::path checkpoint;
  std::filesystem::path out;         // OUT/<sequence>/<frame>.mask.png and .probs.npy
  std::string split = "all";
  int batch_size = 4;
  // The masks' person threshold: this when set, else the checkpoint's unless argmax_only, else argmax.
  std::optional<double> person_threshold;
  bool argmax_only = false;
  RunOptions run;
};

struct InferResult {
  std::int64_t frames = 0;
  double milliseconds_per_frame = 0.0;  // network only
};

// One frame's prediction: the mask by the checkpoint's decision rule (its person threshold,
// infer/model/checkpoint.hpp, else argmax), what infer and run write, and the mask by argmax, the
// paper's rule its metrics use. The same vector twice without a threshold.
struct FramePrediction {
  std::vector<std::uint8_t> mask;
  std::vector<std::uint8_t> argmax_mask;
};

// A checkpoint's network kept loaded to predict frame after frame as frames arrive (`radar4d run
// --live`). Each frame's five views (network_shape(), the checkpoint's point statistics and
// realization) go in as they come; once the network's T frames are in, predict() gives the
// newest frame's masks from it and its T − 1 predecessors, exactly as `infer` does for that
// frame of a dataset (the same normalisation, network and rules). Not thread-safe: one thread
// pushes and predicts.
class FramePredictor {
 public:
  virtual ~FramePredictor() = default;
  virtual int frames() const = 0;  // T
  virtual std::optional<double> person_threshold() const = 0;  // the checkpoint's; nullopt: argmax
  // std::invalid_argument when a view is not its network_shape().
  virtual void push(const HeatmapSet& views) = 0;
  virtual bool ready() const = 0;  // T frames pushed
  // The 128 × 128 masks (row-major, 1 = person) of the newest frame; std::logic_error unless ready().
  virtual FramePrediction predict() = 0;
};

class NetworkModule {
 public:
  virtual ~NetworkModule() = default;
  // Trainable parameters of `variant` at `width`, counted on a freshly built network.
  virtual std::int64_t trainable_parameters(std::string_view variant, double width) const = 0;
  // A PyTorch state_dict into a native checkpoint; InputError naming the file for a state_dict
  // that does not fit the variant (missing, extra or wrongly shaped tensors).
  virtual CheckpointSummary import_state_dict(const ImportRequest& request) const = 0;
  // A native checkpoint into a plain state_dict that torch.load reads.
  virtual CheckpointSummary export_state_dict(const std::filesystem::path& checkpoint,
                                              const std::filesystem::path& out) const = 0;
  virtual CheckpointSummary describe_checkpoint(const std::filesystem::path& checkpoint) const = 0;
  virtual TrainResult train(const TrainRequest& request) const = 0;
  virtual EvalResult evaluate(const EvalRequest& request) const = 0;
  virtual InferResult infer(const InferRequest& request) const = 0;
  // The checkpoint loaded for frame-by-frame prediction on run.device with run.threads. InputError
  // naming the file for a bad checkpoint, or one that records no normalisation (imported from
  // PyTorch: `infer` on a dataset takes the dataset's statistics instead).
  virtual std::unique_ptr<FramePredictor> open_predictor(const std::filesystem::path& checkpoint,
                                                         const RunOptions& run) const = 0;
};

// The module file: $RADAR4D_NETWORKS_MODULE when set, else the first that exists of
// libradar4d_networks.so in the folder of the running executable (the build tree) and
// <that folder>/../lib/radar4d/libradar4d_networks.so (an installation: PREFIX/bin/radar4d);
// the former when neither does.
std::filesystem::path network_module_path();

// Loads the module on first use (thread-safe) and returns its interface. std::runtime_error
// naming the file and dlerror()'s reason when it cannot be loaded.
const NetworkModule& network_module();

}  // namespace radar4d::infer

// The one symbol the module exports (C linkage, so dlsym finds it by this name).
extern "C" const radar4d::infer::NetworkModule* radar4d_network_module();
