// radar4d train DATASET --model VARIANT --out RUNDIR [...]: trains a TMVA4D variant through the
// network module (infer/training/trainer.hpp has the run folder's files).
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.hpp"
#include "app/run_options.hpp"
#include "core/error.hpp"
#include "infer/model/network_module.hpp"
#include "infer/model/variants.hpp"

namespace radar4d::app {
namespace {

struct TrainOptions {
  infer::TrainRequest request;
  std::string dataset;
  std::string run_dir;
  std::string flips = "physical";
};

int run_train(TrainOptions& options) {
  infer::TrainRequest& request = options.request;
  request.dataset = options.dataset;
  request.run_dir = options.run_dir;
  const auto flips = infer::flip_mode_from_string(options.flips);
  if (!flips) throw UsageError("--flips: expected physical, reference or none, got '" + options.flips + "'");
  request.flips = *flips;
  infer::tmva4d_variant(request.variant);  // an unknown variant fails before the module loads
  infer::scaled_channels(128, request.width);

  RunReporter reporter(request.run, "train", "steps");
  const infer::TrainResult result = infer::network_module().train(request);
  reporter.finish();

  const nlohmann::json& best = result.summary.at("best");
  std::printf("trained %s (width %g) for %lld steps\n", request.variant.c_str(), request.width,
              static_cast<long long>(result.steps));
  if (best.at("mean_dice").is_number()) {
    std::printf("best validation (%s) at step %lld: mean Dice %.4f, person Dice %.4f\n",
                result.summary.at("validation_split").get<std::string>().c_str(),
                static_cast<long long>(best.at("step").get<std::int64_t>()), best.at("mean_dice").get<double>(),
                best.at("person_dice").get<double>());
  }
  std::printf("best checkpoint  %s\nlast checkpoint  %s\n", result.best_checkpoint.string().c_str(),
              result.last_checkpoint.string().c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

Command add_train_command(CLI::App& app) {
  auto options = std::make_shared<TrainOptions>();
  infer::TrainRequest& r = options->request;
  CLI::App* cmd = app.add_subcommand("train", "Train a TMVA4D variant on a Dataset4d dataset");
  cmd->add_option("dataset", options->dataset, "Dataset4d folder (or the folder holding it)")->required();
  std::string variants;
  for (const infer::VariantInfo& v : infer::tmva4d_variants()) variants += (variants.empty() ? "" : ", ") + v.name;
  cmd->add_option("--model", r.variant, "Variant: " + variants)->required();
  cmd->add_option("--out", options->run_dir,
                  "Run folder: best.ckpt, last.ckpt, last.optimizer.pt, log.csv, curves.png, summary.json")
      ->required();
  cmd->add_option("--width", r.width, "Width multiplier of the 128-filter layers, in (0, 4]")->capture_default_str();
  cmd->add_option("--convlstm-time-padding", r.convlstm_time_padding,
                  "tmva4d-convlstm: time padding of its 3D blocks (1 keeps T = 5 for the ConvLSTMs, 0 gives 1)")
      ->capture_default_str();
  cmd->add_option("--loss", r.loss, "Loss: wce, sdice or wce_w10sdice")->capture_default_str();
  cmd->add_option("--epochs", r.epochs, "Epochs")->capture_default_str();
  cmd->add_option("--batch", r.batch_size, "Samples per batch (a batch never mixes sequences)")->capture_default_str();
  cmd->add_option("--lr", r.learning_rate, "Adam learning rate")->capture_default_str();
  cmd->add_option("--lr-decay", r.lr_decay, "Factor applied to the learning rate every --lr-decay-epochs")
      ->capture_default_str();
  cmd->add_option("--lr-decay-epochs", r.lr_decay_epochs, "Epochs between learning-rate decays")->capture_default_str();
  cmd->add_option("--frames", r.frames, "Input frames T (0: the variant's; any other value must equal it)")
      ->capture_default_str();
  cmd->add_option("--realization", r.realization, "Expected cell realization of the dataset (default: the dataset's)");
  cmd->add_option("--flips", options->flips,
                  "Training flips: physical (azimuth/elevation axes), reference (the public code's rows and columns), none")
      ->capture_default_str();
  cmd->add_option("--val-every", r.validation_every_steps, "Validate every N steps (0: once per epoch)")
      ->capture_default_str();
  cmd->add_option("--max-steps", r.max_steps, "Stop after N optimizer steps (0: all epochs)")->capture_default_str();
  cmd->add_flag("--resume", r.resume, "Continue the run in --out from its last.ckpt");
  cmd->add_option("--seed", r.seed, "Seed of the initialisation, batch order and flips")->capture_default_str();
  add_run_options(*cmd, r.run);
  return [options]() { return run_train(*options); };
}

}  // namespace radar4d::app
