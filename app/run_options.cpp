#include "app/run_options.hpp"

#include <spdlog/spdlog.h>

namespace radar4d::app {

void add_run_options(CLI::App& command, infer::RunOptions& run) {
  command.add_option("--threads", run.threads, "LibTorch threads (0: all cores)")->capture_default_str();
  command.add_option("--device", run.device, "cpu or cuda (cuda needs a LibTorch built with CUDA)")
      ->capture_default_str();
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
