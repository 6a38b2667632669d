// radar4d eval DATASET --checkpoint CKPT [--split Test] [--by TAG...] [--out FILE]: the paper's
// metrics of a checkpoint on a split (infer/training/evaluation.hpp), printed as a table of class
// person (overall, then per tag value) and written as JSON, by default beside the checkpoint as
// metrics-<split>.json (so evaluating never drops a file into whatever folder the shell is in).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.hpp"
#include "app/run_options.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "infer/model/network_module.hpp"

namespace radar4d::app {
namespace {

struct EvalOptions {
  infer::EvalRequest request;
  std::string dataset;
  std::string checkpoint;
  std::string out;
};

// The metrics file's folder must take a file before the evaluation starts, not after it (minutes
// on a real split): the default folder is the checkpoint's, which for an installed shipped model
// may be read-only.
void require_writable_folder(const std::filesystem::path& file) {
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!ec && folder_takes_a_file(folder)) return;
  throw UsageError(file.string() + ": cannot write the metrics into " + folder.string() +
                   (ec ? " (" + ec.message() + ")" : "") + "; choose another --out");
}

void print_row(const std::string& name, const nlohmann::json& entry) {
  const nlohmann::json& person = entry.at("person");
  const nlohmann::json& oracle = entry.at("resolution_oracle").at("person");
  std::printf("%-32s %7lld %8.4f %8.4f %10.4f %8.4f %12.4f %11.4f\n", name.c_str(),
              static_cast<long long>(entry.at("frames").get<std::int64_t>()), person.at("dice").get<double>(),
              person.at("iou").get<double>(), person.at("precision").get<double>(), person.at("recall").get<double>(),
              oracle.at("dice").get<double>(), oracle.at("iou").get<double>());
}

int run_eval(EvalOptions& options) {
  infer::EvalRequest& request = options.request;
  request.dataset = options.dataset;
  request.checkpoint = options.checkpoint;
  request.metrics_out = options.out.empty()
                            ? request.checkpoint.parent_path() / ("metrics-" + request.split + ".json")
                            : std::filesystem::path(options.out);
  require_writable_folder(request.metrics_out);
  RunReporter reporter(request.run, "eval", "frames");
  const infer::EvalResult result = infer::network_module().evaluate(request);
  reporter.finish();

  const nlohmann::json& metrics = result.metrics;
  std::printf("class person, split %s\n", request.split.c_str());
  std::printf("%-32s %7s %8s %8s %10s %8s %12s %11s\n", "", "frames", "dice", "iou", "precision", "recall", "oracle dice",
              "oracle iou");
  print_row("all", metrics);
  if (metrics.contains("by")) {
    for (const std::string& tag : request.by) {
      for (const auto& [value, entry] : metrics.at("by").at(tag).items()) print_row(tag + "=" + value, entry);
    }
  }
  std::printf("oracle: what the EA view's 28 x 44 cells allow a perfect detector (resolution_oracle in the metrics)\n");
  std::printf("metrics written to %s\n", request.metrics_out.string().c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

Command add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  infer::EvalRequest& r = options->request;
  CLI::App* cmd = app.add_subcommand("eval", "The paper's metrics (Dice, IoU, precision, recall) of a checkpoint on a split");
  cmd->add_option("dataset", options->dataset, "Dataset4d folder (or the folder holding it)")->required();
  cmd->add_option("--checkpoint", options->checkpoint, "Native checkpoint (radar4d train or radar4d models import)")
      ->required();
  cmd->add_option("--split", r.split, "Train, Validation, Test or all")->capture_default_str();
  cmd->add_option("--by", r.by, "Break the metrics down by these scene tags (seq_tags.json: environment, motion, ...)");
  cmd->add_option("--out", options->out, "metrics.json to write (default: CKPT's folder/metrics-<split>.json)");
  cmd->add_option("--batch", r.batch_size, "Samples per batch")->capture_default_str();
  add_run_options(*cmd, r.run);
  return [options]() { return run_eval(*options); };
}

}  // namespace radar4d::app
