#include "infer/training/trainer.hpp"

#include <torch/torch.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "infer/dataset/dataset4d.hpp"
#include "infer/metrics/decision_threshold.hpp"
#include "infer/metrics/segmentation_metrics.hpp"
#include "infer/model/checkpoint.hpp"
#include "infer/model/losses.hpp"
#include "infer/model/tmva4d.hpp"
#include "infer/training/batch_tensors.hpp"
#include "infer/training/samples.hpp"
#include "infer/training/training_images.hpp"

namespace radar4d::infer {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The dataset as the command line named it (relative to the folder train ran in, if it was
// relative), so that a checkpoint or summary shipped from a work folder does not record the
// absolute path of the machine it was trained on.
std::string dataset_as_given(const fs::path& root) { return root.lexically_normal().generic_string(); }

constexpr const char* kBestCheckpoint = "best.ckpt";
constexpr const char* kLastCheckpoint = "last.ckpt";
constexpr const char* kOptimizerState = "last.optimizer.pt";
// The optimizer state it replaced, kept until the next save: a run killed between saving the two
// files of a checkpoint finds its last.ckpt's state in one of them.
constexpr const char* kPreviousOptimizerState = "previous.optimizer.pt";
constexpr const char* kStagedCheckpoint = ".last.ckpt.next";
constexpr const char* kLogFile = "log.csv";
constexpr const char* kCurvesFile = "curves.png";
constexpr const char* kSummaryFile = "summary.json";
constexpr const char* kLogHeader = "step,epoch,lr,train_loss,val_mean_dice,val_person_dice";
// The key under which the optimizer archive records the step it belongs to.
constexpr const char* kArchiveStepKey = "radar4d_step";

// The realization the dataset records (dataset_stats.json's "made_by"), or empty when it says none.
std::string dataset_realization(const Dataset4dIndex& dataset) {
  const fs::path file = dataset.root / "dataset_stats.json";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return {};
  const json stats = read_json_file(file);
  if (stats.contains("made_by") && stats.at("made_by").is_object() && stats.at("made_by").contains("realization") &&
      stats.at("made_by").at("realization").is_string()) {
    return stats.at("made_by").at("realization").get<std::string>();
  }
  return {};
}

struct LogRow {
  std::int64_t step = 0;
  std::int64_t epoch = 0;  // 1-based
  double learning_rate = 0.0;
  double train_loss = 0.0;
  std::optional<double> validation_mean_dice;
  std::optional<double> validation_person_dice;
};

std::string csv_number(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

std::string csv_line(const LogRow& row) {
  std::string line = std::to_string(row.step) + "," + std::to_string(row.epoch) + "," + csv_number(row.learning_rate) +
                     "," + csv_number(row.train_loss) + ",";
  if (row.validation_mean_dice) line += csv_number(*row.validation_mean_dice);
  line += ",";
  if (row.validation_person_dice) line += csv_number(*row.validation_person_dice);
  return line;
}

// The rows of a run's log.csv up to `last_step` (a killed run may have logged steps after its
// last checkpoint; those are run again). InputError naming the file for a malformed log.
std::vector<LogRow> read_log(const fs::path& file, std::int64_t last_step) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "--resume: the run's log is missing");
  std::vector<LogRow> rows;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1) {
      if (line != kLogHeader) throw InputError(file.string(), 1, std::string("expected the header ") + kLogHeader);
      continue;
    }
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string field;
    while (std::getline(s, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    try {
      if (fields.size() != 6) throw std::invalid_argument("fields");
      LogRow row;
      row.step = std::stoll(fields[0]);
      row.epoch = std::stoll(fields[1]);
      row.learning_rate = std::stod(fields[2]);
      row.train_loss = std::stod(fields[3]);
      if (!fields[4].empty()) row.validation_mean_dice = std::stod(fields[4]);
      if (!fields[5].empty()) row.validation_person_dice = std::stod(fields[5]);
      if (row.step <= last_step) rows.push_back(row);
    } catch (const std::exception&) {
      throw InputError(file.string(), line_number, "expected six comma-separated columns: " + std::string(kLogHeader));
    }
  }
  return rows;
}

std::string log_text(const std::vector<LogRow>& rows) {
  std::string text = std::string(kLogHeader) + "\n";
  for (const LogRow& row : rows) text += csv_line(row) + "\n";
  return text;
}

bool write_curves(const fs::path& file, const std::vector<LogRow>& rows) {
  std::vector<CurvePoint> loss, mean_dice, person_dice;
  for (const LogRow& row : rows) {
    loss.push_back({row.step, row.train_loss});
    if (row.validation_mean_dice) mean_dice.push_back({row.step, *row.validation_mean_dice});
    if (row.validation_person_dice) person_dice.push_back({row.step, *row.validation_person_dice});
  }
  return write_training_curves(file, loss, mean_dice, person_dice);
}

struct ValidationScore {
  double mean_dice = 0.0;    // over the classes
  double person_dice = 0.0;
  ThresholdSweep::Choice threshold;  // the person threshold with the best person Dice
};

ValidationScore validate(Tmva4dNet& net, const Dataset4dIndex& dataset, const std::vector<SampleRef>& samples,
                         const std::vector<BatchRange>& batches, const ViewNormalisation& normalisation,
                         const torch::Device& device) {
  ConfusionMatrix matrix(2);
  ThresholdSweep sweep;
  for_each_prediction(net, dataset, samples, batches, normalisation, /*with_masks=*/true, device,
                      [&](const SampleBatch& batch, const torch::Tensor& logits) {
                        matrix.add(batch.masks, predicted_labels(logits));
                        sweep.add(batch.masks, person_probabilities(logits));
                      });
  const double background = matrix.metrics(0).dice, person = matrix.metrics(1).dice;
  return {(background + person) / 2.0, person, sweep.best()};
}

// Where the run stands: what --resume restores besides the tensors.
struct RunState {
  std::int64_t step = 0;
  std::optional<double> best_mean_dice;
  double best_person_dice = 0.0;
  std::int64_t best_step = 0;
  nlohmann::json best_decision;  // best.ckpt's "decision" (null before the first validation)
  std::optional<ValidationScore> last_score;
};

// The state recorded in a checkpoint's "training" entry; InputError naming `file` when malformed.
RunState restored_state(const json& training, const std::string& file) {
  try {
    RunState state;
    state.step = training.at("step").get<std::int64_t>();
    if (training.at("best_mean_dice").is_number()) {
      state.best_mean_dice = training.at("best_mean_dice").get<double>();
      state.best_person_dice = training.at("best_person_dice").get<double>();
      state.best_step = training.at("best_step").get<std::int64_t>();
      state.best_decision = training.value("best_decision", json());
    }
    if (training.at("mean_dice").is_number()) {
      ValidationScore last;
      last.mean_dice = training.at("mean_dice").get<double>();
      last.person_dice = training.at("person_dice").get<double>();
      state.last_score = last;
    }
    if (state.step < 0) throw std::invalid_argument("step");
    return state;
  } catch (const std::exception&) {
    throw InputError(file, 0, "--resume: the training state in the metadata is malformed");
  }
}

json optional_number(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }

void check_request(const TrainRequest& request) {
  if (request.epochs < 1) throw UsageError("--epochs: expected at least 1");
  if (request.batch_size < 1) throw UsageError("--batch: expected at least 1");
  if (!(request.learning_rate > 0.0) || !std::isfinite(request.learning_rate)) throw UsageError("--lr: expected a positive number");
  if (!(request.lr_decay > 0.0) || !std::isfinite(request.lr_decay)) throw UsageError("--lr-decay: expected a positive number");
  if (request.lr_decay_epochs < 1) throw UsageError("--lr-decay-epochs: expected at least 1");
  if (request.validation_every_steps < 0) throw UsageError("--val-every: expected 0 (each epoch) or more");
  if (request.max_steps < 0) throw UsageError("--max-steps: expected 0 (all epochs) or more");
  if (request.run_dir.empty()) throw UsageError("--out: a run folder is needed");
}

}  // namespace

TrainResult train_tmva4d(const TrainRequest& request) {
  check_request(request);
  const VariantInfo& variant = tmva4d_variant(request.variant);
  scaled_channels(128, request.width);  // rejects a bad width before any work
  if (const std::string error = convlstm_time_padding_error(variant, request.convlstm_time_padding); !error.empty()) {
    throw UsageError("--convlstm-time-padding " + std::to_string(request.convlstm_time_padding) + ": " + error);
  }
  const int frames = request.frames == 0 ? variant.frames : request.frames;
  if (frames != variant.frames) {
    throw UsageError("--frames " + std::to_string(request.frames) + ": " + variant.name + " takes T = " +
                     std::to_string(variant.frames) + " frames");
  }
  const std::optional<LossKind> loss_kind = loss_from_string(request.loss);
  if (!loss_kind) {
    std::string names;
    for (const std::string& n : loss_names()) names += (names.empty() ? "" : ", ") + n;
    throw UsageError("--loss: unknown '" + request.loss + "'; expected one of " + names);
  }
  if (!request.realization.empty() && !realization_from_string(request.realization)) {
    throw UsageError("--realization: unknown '" + request.realization + "'");
  }
  const RunSetup setup = start_run(request.run);
  const torch::Device device = setup.device;
  const int threads = setup.threads;
  auto notice = [&](const std::string& message) {
    if (request.run.notice) request.run.notice(message);
  };

  const Dataset4dIndex dataset = open_dataset4d(request.dataset);
  std::string realization = dataset_realization(dataset);
  if (!request.realization.empty()) {
    if (!realization.empty() && realization != request.realization) {
      throw UsageError("--realization " + request.realization + ": " + dataset.root.string() + " was made with " + realization);
    }
    realization = request.realization;
  }

  const std::vector<SampleRef> train_samples = list_samples(dataset, sequences_of_split(dataset, "Train"), frames);
  if (train_samples.empty()) {
    throw InputError(dataset.root.string(), 0,
                     "no training sample: the Train sequences hold no frame with " + std::to_string(frames - 1) +
                         " predecessors (" + variant.name + " takes T = " + std::to_string(frames) + ")");
  }
  std::vector<SampleRef> validation_samples = list_samples(dataset, sequences_of_split(dataset, "Validation"), frames);
  std::string validation_split = "Validation";
  if (validation_samples.empty()) {
    validation_samples = train_samples;
    validation_split = "Train";
    notice("no Validation sample in " + dataset.root.string() + ": validating on the Train split");
  }
  const std::vector<BatchRange> train_batches = make_batches(train_samples, request.batch_size);
  const std::vector<BatchRange> validation_batches = make_batches(validation_samples, request.batch_size);
  const auto steps_per_epoch = static_cast<std::int64_t>(train_batches.size());
  const std::int64_t total_steps = request.max_steps > 0 ? request.max_steps : request.epochs * steps_per_epoch;
  const std::int64_t validation_every = request.validation_every_steps > 0 ? request.validation_every_steps : steps_per_epoch;

  const ViewNormalisation normalisation = normalisation_of(dataset);
  const json pcd_stats = read_json_file(dataset.root / "pcd_stats.json");
  const torch::Tensor class_weights =
      torch::tensor({dataset.background_weight, dataset.person_weight}, torch::kFloat32).to(device);

  // What fixes the run's path (the checkpoints record it, and --resume must match it) and what
  // only says how far it goes or how often it is looked at (the summary records that).
  json config = {{"variant", variant.name},
                       {"width", request.width},
                       {"frames", frames},
                       {"loss", std::string(to_string(*loss_kind))},
                       {"batch_size", request.batch_size},
                       {"learning_rate", request.learning_rate},
                       {"lr_decay", request.lr_decay},
                       {"lr_decay_epochs", request.lr_decay_epochs},
                       {"flips", std::string(to_string(request.flips))},
                       {"seed", request.seed}};
  if (variant.temporal == TemporalKind::kConvLstm) config["convlstm_time_padding"] = request.convlstm_time_padding;
  const json extent = {{"epochs", request.epochs},
                       {"max_steps", request.max_steps},
                       {"validation_every_steps", request.validation_every_steps}};

  // The network, its optimizer and where the run stands: new, or restored from last.ckpt.
  const fs::path& run_dir = request.run_dir;
  const fs::path last_file = run_dir / kLastCheckpoint, best_file = run_dir / kBestCheckpoint;
  const fs::path optimizer_file = run_dir / kOptimizerState, log_file = run_dir / kLogFile;
  const fs::path previous_optimizer_file = run_dir / kPreviousOptimizerState, staged_file = run_dir / kStagedCheckpoint;
  std::error_code ec;
  Tmva4dNet net{nullptr};
  RunState state;
  std::vector<LogRow> log;
  json resumed_training;
  // A run killed before its first checkpoint leaves only log.csv: there is nothing to continue,
  // so both a resume and a new start begin again from step 0 (and say so).
  const bool stopped_before_a_checkpoint = !fs::exists(last_file, ec) && fs::exists(log_file, ec);
  if (stopped_before_a_checkpoint && request.run.notice) {
    request.run.notice(run_dir.string() + " holds a run that stopped before its first checkpoint: starting it again");
  }
  const bool resuming = request.resume && !stopped_before_a_checkpoint;
  if (resuming) {
    if (!fs::is_regular_file(last_file, ec)) {
      throw InputError(last_file.string(), 0, "--resume: no such file (nothing to resume in " + run_dir.string() + ")");
    }
    LoadedCheckpoint last = load_checkpoint(last_file);
    const json& meta = last.meta;
    if (!meta.contains("training") || !meta.at("training").is_object() || !meta.at("training").contains("config") ||
        !meta.at("training").at("config").is_object()) {
      throw InputError(last_file.string(), 0, "--resume: not a checkpoint of a training run (no training state)");
    }
    resumed_training = meta.at("training");
    // Epochs, max_steps and the validation interval may change: they extend or inspect a run
    // without changing its path.
    for (const auto& [key, value] : config.items()) {
      const json was = resumed_training.at("config").value(key, json());
      if (was != value) {
        throw UsageError("--resume: " + run_dir.string() + " was trained with " + key + " = " + was.dump() + ", not " +
                         value.dump());
      }
    }
    state = restored_state(resumed_training, last_file.string());
    net = last.net;
    log = read_log(log_file, state.step);
  } else {
    if (fs::exists(last_file, ec)) {
      throw UsageError(run_dir.string() + " already holds a training run: pass --resume to continue it, or choose another --out");
    }
    torch::manual_seed(request.seed);
    net = Tmva4dNet(Tmva4dOptions{variant.name, request.width, 2, request.convlstm_time_padding});
  }
  const bool made_run_dir = !fs::exists(run_dir, ec);
  fs::create_directories(run_dir, ec);
  if (ec) throw UsageError("cannot create the run folder " + run_dir.string() + ": " + ec.message());
  // A fresh run that fails before its first checkpoint (a bad frame in the first batches) leaves
  // nothing behind: its log.csv goes, and the run folder when this run made it.
  struct FreshRunCleanup {
    const fs::path& run_dir;
    const fs::path& log_file;
    bool made_run_dir;
    bool armed;
    ~FreshRunCleanup() {
      if (!armed) return;
      std::error_code ignored;
      fs::remove(log_file, ignored);
      fs::remove(run_dir / kStagedCheckpoint, ignored);
      if (made_run_dir && fs::is_empty(run_dir, ignored)) fs::remove(run_dir, ignored);
    }
  } cleanup{run_dir, log_file, made_run_dir, !resuming};
  net->to(device);
  net->train();
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(request.learning_rate));
  if (resuming) {
    // last.ckpt's own step's state: last.optimizer.pt, or previous.optimizer.pt when the run was
    // killed while saving, after the optimizer state moved in and before the checkpoint did.
    bool restored = false;
    for (const fs::path& file : {optimizer_file, previous_optimizer_file}) {
      try {
        torch::serialize::InputArchive archive;
        archive.load_from(file.string(), device);
        torch::Tensor archived_step;
        archive.read(kArchiveStepKey, archived_step);
        if (archived_step.item<std::int64_t>() != state.step) continue;
        optimizer.load(archive);
        restored = true;
        break;
      } catch (const std::exception&) {
        continue;
      }
    }
    if (!restored) {
      throw InputError(optimizer_file.string(), 0,
                       "--resume: missing, unreadable, or not the optimizer state of last.ckpt's step " +
                           std::to_string(state.step) + " (nor is " + previous_optimizer_file.filename().string() + ")");
    }
  }
  // The log holds the rows up to the restored step; the run appends to it.
  write_file_atomically(log_file, log_text(log));
  std::ofstream log_out(log_file, std::ios::app);

  auto decision_of = [&](const ValidationScore& score) {
    json decision = decision_json(score.threshold.threshold, validation_split, score.threshold.person.dice, score.person_dice);
    decision["step"] = state.step;
    return decision;
  };
  auto checkpoint_meta = [&](const std::optional<ValidationScore>& score) {
    json training = {{"config", config},
                     {"dataset", dataset_as_given(dataset.root)},
                     {"validation_split", validation_split},
                     {"step", state.step},
                     {"epoch", (state.step + steps_per_epoch - 1) / steps_per_epoch},  // of the last step, 1-based
                     {"steps_per_epoch", steps_per_epoch},
                     {"best_mean_dice", optional_number(state.best_mean_dice)},
                     {"best_person_dice", state.best_person_dice},
                     {"best_step", state.best_step},
                     {"best_decision", state.best_decision},
                     {"mean_dice", score ? json(score->mean_dice) : json(nullptr)},
                     {"person_dice", score ? json(score->person_dice) : json(nullptr)}};
    json meta = {{"normalisation", to_json(normalisation)}, {"pcd_stats", pcd_stats}, {"training", training}};
    meta["realization"] = realization.empty() ? json(nullptr) : json(realization);
    // The person threshold this step's validation chose, so that the checkpoint predicts with it.
    if (score) meta[kDecisionKey] = decision_of(*score);
    return meta;
  };
  auto save_last = [&]() {
    // Both files complete under other names first; then the optimizer state moves in (the one
    // it replaces kept as previous.optimizer.pt), then the checkpoint. Killed between any two
    // steps, last.ckpt's own step's optimizer state is in one of the two files.
    save_checkpoint(staged_file, net, checkpoint_meta(state.last_score));
    torch::serialize::OutputArchive archive;
    optimizer.save(archive);
    archive.write(kArchiveStepKey, torch::tensor(state.step, torch::kInt64));
    const fs::path temporary = temporary_path_for(optimizer_file);
    archive.save_to(temporary.string());
    std::error_code ignored;
    if (fs::exists(optimizer_file, ignored)) fs::rename(optimizer_file, previous_optimizer_file);
    commit_temporary(temporary, optimizer_file);
    commit_temporary(staged_file, last_file);
    cleanup.armed = false;
  };

  const auto started = std::chrono::steady_clock::now();
  std::int64_t order_epoch = -1;
  std::vector<std::size_t> order;
  double last_loss = std::nan("");
  while (state.step < total_steps) {
    const std::int64_t epoch = state.step / steps_per_epoch;
    if (epoch != order_epoch) {
      order = batch_order(train_batches.size(), request.seed, epoch);
      order_epoch = epoch;
    }
    const BatchRange range = train_batches[order[static_cast<std::size_t>(state.step % steps_per_epoch)]];
    // StepLR: × lr_decay every lr_decay_epochs epochs.
    const double learning_rate =
        request.learning_rate * std::pow(request.lr_decay, static_cast<double>(epoch / request.lr_decay_epochs));
    for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(learning_rate);

    SampleBatch batch = load_batch(dataset, std::span(train_samples).subspan(range.begin, range.size()), frames,
                                   normalisation, /*with_masks=*/true);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      apply_flips(batch, i, request.flips, draw_flips(request.flips, request.seed, epoch, range.begin + i));
    }
    optimizer.zero_grad();
    const torch::Tensor logits = forward(net, network_inputs(batch, device));
    const torch::Tensor loss = segmentation_loss(*loss_kind, logits, mask_targets(batch, device), class_weights);
    loss.backward();
    optimizer.step();
    ++state.step;
    last_loss = loss.item<double>();

    LogRow row{state.step, epoch + 1, learning_rate, last_loss, std::nullopt, std::nullopt};
    const bool validation_due = state.step % validation_every == 0 || state.step == total_steps;
    std::optional<ValidationScore> score;
    if (validation_due) {
      score = validate(net, dataset, validation_samples, validation_batches, normalisation, device);
      row.validation_mean_dice = score->mean_dice;
      row.validation_person_dice = score->person_dice;
    }
    // The row before the checkpoints: a run killed in between resumes from the previous
    // checkpoint and drops the rows after it, so the log never lacks a step.
    log.push_back(row);
    log_out << csv_line(row) << "\n";
    log_out.flush();
    if (!log_out) throw std::runtime_error("cannot write " + log_file.string() + ": " + std::strerror(errno));
    if (score) {
      state.last_score = score;
      if (!state.best_mean_dice || score->mean_dice > *state.best_mean_dice) {
        state.best_mean_dice = score->mean_dice;
        state.best_person_dice = score->person_dice;
        state.best_step = state.step;
        state.best_decision = decision_of(*score);
        save_checkpoint(best_file, net, checkpoint_meta(score));
      }
      save_last();
    }
    if (request.run.progress) {
      char status[96];
      if (state.last_score) {
        std::snprintf(status, sizeof status, "loss %.4f · val dice %.3f (person %.3f)", last_loss, state.last_score->mean_dice,
                      state.last_score->person_dice);
      } else {
        std::snprintf(status, sizeof status, "loss %.4f", last_loss);
      }
      request.run.progress({state.step, total_steps, status});
    }
  }
  log_out.close();
  if (!log_out) throw std::runtime_error("cannot write " + log_file.string());
  const double seconds = seconds_since(started);
  const bool curves = write_curves(run_dir / kCurvesFile, log);

  TrainResult result;
  result.best_checkpoint = best_file;
  result.last_checkpoint = last_file;
  result.steps = state.step;
  result.best_mean_dice = state.best_mean_dice.value_or(0.0);
  result.summary = {{"variant", variant.name},
                    {"width", request.width},
                    {"frames", frames},
                    {"loss", std::string(to_string(*loss_kind))},
                    {"dataset", dataset_as_given(dataset.root)},
                    {"realization", realization.empty() ? json(nullptr) : json(realization)},
                    {"train_samples", train_samples.size()},
                    {"validation_samples", validation_samples.size()},
                    {"validation_split", validation_split},
                    {"steps", state.step},
                    {"steps_per_epoch", steps_per_epoch},
                    {"epochs", (state.step + steps_per_epoch - 1) / steps_per_epoch},
                    {"resumed_from_step", resuming ? json(resumed_training.at("step")) : json(nullptr)},
                    {"final_train_loss", std::isnan(last_loss) ? json(nullptr) : json(last_loss)},
                    {"best", {{"checkpoint", best_file.string()},
                              {"step", state.best_step},
                              {"mean_dice", optional_number(state.best_mean_dice)},
                              {"person_dice", state.best_person_dice},
                              {"decision", state.best_decision}}},
                    {"last", {{"checkpoint", last_file.string()},
                              {"step", state.step},
                              {"mean_dice", state.last_score ? json(state.last_score->mean_dice) : json(nullptr)},
                              {"person_dice", state.last_score ? json(state.last_score->person_dice) : json(nullptr)}}},
                    {"curves", curves ? json((run_dir / kCurvesFile).string()) : json(nullptr)},
                    {"device", request.run.device},
                    {"threads", threads},
                    {"seconds", seconds},
                    {"config", config},
                    {"extent", extent}};
  write_file_atomically(run_dir / kSummaryFile, result.summary.dump(2) + "\n");
  return result;
}

}  // namespace radar4d::infer
