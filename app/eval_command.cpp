// radar4d eval DATASET --checkpoint CKPT [--split Test] [--by TAG...] [--out FILE]
// [--threshold T|argmax] [--choose-threshold OUT.ckpt]: the paper's metrics of a checkpoint on a
// split (infer/training/evaluation.hpp), printed as a table of class person (overall, then per
// tag value) beside those of the checkpoint's person threshold, and written as JSON, by default
// beside the checkpoint as metrics-<split>.json (so evaluating never drops a file into whatever
// folder the shell is in). --choose-threshold writes a copy of the checkpoint that predicts with
// the threshold this split likes best.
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
  std::string choose_threshold;
};

// The metrics file's folder must take a file before the evaluation starts, not after it (minutes
// on a real split): the default folder is the checkpoint's, which for an installed shipped model
// may be read-only.
void require_writable_folder(const std::filesystem::path& file, const char* what = "the metrics", const char* option = "--out") {
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!ec && folder_takes_a_file(folder)) return;
  throw UsageError(file.string() + ": cannot write " + std::string(what) + " into " + folder.string() +
                   (ec ? " (" + ec.message() + ")" : "") + "; choose another " + option);
}

// One row: the argmax metrics, the decision rule's Dice and IoU when there is one, the oracle's.
void print_row(const std::string& name, const nlohmann::json& entry) {
  const nlohmann::json& person = entry.at("person");
  const nlohmann::json& oracle = entry.at("resolution_oracle").at("person");
  std::printf("%-32s %7lld %8.4f %8.4f %10.4f %8.4f", name.c_str(), static_cast<long long>(entry.at("frames").get<std::int64_t>()),
              person.at("dice").get<double>(), person.at("iou").get<double>(), person.at("precision").get<double>(),
              person.at("recall").get<double>());
  if (entry.contains("decision")) {
    const nlohmann::json& decided = entry.at("decision").at("person");
    std::printf(" %10.4f %9.4f", decided.at("dice").get<double>(), decided.at("iou").get<double>());
  }
  std::printf(" %12.4f %11.4f\n", oracle.at("dice").get<double>(), oracle.at("iou").get<double>());
}

// 0.9 as "0.90": the grid's twentieths, and any other value to as many digits as it needs.
std::string threshold_text(double threshold) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", threshold);
  if (std::stod(text) != threshold) std::snprintf(text, sizeof text, "%.6g", threshold);
  return text;
}

int run_eval(EvalOptions& options) {
  infer::EvalRequest& request = options.request;
  request.dataset = options.dataset;
  request.checkpoint = options.checkpoint;
  request.choose_threshold_out = options.choose_threshold;
  if (!request.choose_threshold_out.empty()) require_writable_folder(request.choose_threshold_out, "the checkpoint", "--choose-threshold");
  request.metrics_out = options.out.empty()
                            ? request.checkpoint.parent_path() / ("metrics-" + request.split + ".json")
                            : std::filesystem::path(options.out);
  require_writable_folder(request.metrics_out);
  RunReporter reporter(request.run, "eval", "frames");
  const infer::EvalResult result = infer::network_module().evaluate(request);
  reporter.finish();

  const nlohmann::json& metrics = result.metrics;
  std::printf("class person, split %s\n", request.split.c_str());
  std::string threshold_columns;
  if (metrics.contains("decision")) {
    char label[64];
    const double t = metrics.at("decision").at("person_threshold").get<double>();
    std::snprintf(label, sizeof label, " %10s %9s", ("dice@" + threshold_text(t)).c_str(), ("iou@" + threshold_text(t)).c_str());
    threshold_columns = label;
  }
  std::printf("%-32s %7s %8s %8s %10s %8s%s %12s %11s\n", "", "frames", "dice", "iou", "precision", "recall",
              threshold_columns.c_str(), "oracle dice", "oracle iou");
  print_row("all", metrics);
  if (metrics.contains("by")) {
    for (const std::string& tag : request.by) {
      for (const auto& [value, entry] : metrics.at("by").at(tag).items()) print_row(tag + "=" + value, entry);
    }
  }
  std::printf("dice, iou, precision, recall: argmax, the paper's rule (person in the metrics)\n");
  if (metrics.contains("decision")) {
    const nlohmann::json& decision = metrics.at("decision");
    std::printf("dice@T, iou@T: person where its probability exceeds T = %s, the %s threshold (decision in the metrics; "
                "precision %.4f, recall %.4f)\n",
                threshold_text(decision.at("person_threshold").get<double>()).c_str(),
                decision.at("source").get<std::string>() == "checkpoint" ? "checkpoint's" : "--threshold",
                decision.at("person").at("precision").get<double>(), decision.at("person").at("recall").get<double>());
  }
  std::printf("oracle: what the EA view's 28 x 44 cells allow a perfect detector (resolution_oracle in the metrics)\n");
  if (metrics.contains("chosen_threshold")) {
    std::printf("\nperson Dice per threshold on %s:\n", request.split.c_str());
    for (const nlohmann::json& row : metrics.at("thresholds")) {
      std::printf("  %-5s %8.4f\n", threshold_text(row.at("threshold").get<double>()).c_str(),
                  row.at("person").at("dice").get<double>());
    }
    const nlohmann::json& chosen = metrics.at("chosen_threshold");
    std::printf("chosen person threshold %s (dice %.4f); checkpoint with it written to %s\n",
                threshold_text(chosen.at("person_threshold").get<double>()).c_str(),
                chosen.at("person").at("dice").get<double>(), chosen.at("checkpoint").get<std::string>().c_str());
  }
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
  add_threshold_option(*cmd, r.person_threshold, r.argmax_only);
  cmd->add_option("--choose-threshold", options->choose_threshold,
                  "Write CKPT with the person threshold that gives this split the best Dice to this file "
                  "(choose it on Validation, not Test)");
  add_run_options(*cmd, r.run);
  return [options]() { return run_eval(*options); };
}

}  // namespace radar4d::app
