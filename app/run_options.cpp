#include "app/run_options.hpp"

#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>

#include <exception>
#include <string>

#include "infer/metrics/decision_threshold.hpp"

namespace radar4d::app {

void add_run_options(CLI::App& command, infer::RunOptions& run) {
  command.add_option("--threads", run.threads, "LibTorch threads (0: all cores)")->capture_default_str();
  command.add_option("--device", run.device, "cpu or cuda (cuda needs a LibTorch built with CUDA)")
      ->capture_default_str();
}

void add_threshold_option(CLI::App& command, std::optional<double>& threshold, bool& argmax_only) {
  command
      .add_option_function<std::string>(
          "--threshold",
          [&threshold, &argmax_only](const std::string& text) {
            if (text == "argmax") {
              threshold.reset();
              argmax_only = true;
              return;
            }
            double value = 0;
            std::size_t used = 0;
            try {
              value = std::stod(text, &used);
            } catch (const std::exception&) {
              used = 0;
            }
            if (used != text.size() || !infer::is_person_threshold(value)) {
              throw CLI::ValidationError("--threshold", "expected a person probability strictly between 0 and 1, or argmax; got " + text);
            }
            threshold = value;
            argmax_only = false;
          },
          "Person decision threshold instead of the checkpoint's (a probability in (0, 1)), or argmax to ignore it")
      ->type_name("T|argmax");
}

RunReporter::RunReporter(infer::RunOptions& run, std::string what, std::string unit)
    : run_(run), what_(std::move(what)), unit_(std::move(unit)) {
  run_.progress = [this](const infer::ProgressReport& report) {
    if (!bar_) bar_.emplace(what_, static_cast<size_t>(report.total), unit_);
    bar_->advance(static_cast<size_t>(report.done), report.status);
  };
  run_.notice = [](const std::string& message) { spdlog::warn("{}", message); };
}

RunReporter::~RunReporter() {
  run_.progress = nullptr;
  run_.notice = nullptr;
}

void RunReporter::finish() {
  if (bar_) bar_->finish();
}

}  // namespace radar4d::app
