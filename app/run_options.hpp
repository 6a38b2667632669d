// What train, eval and infer share on the command line: --threads and --device, and the
// network module's reports shown as a progress bar and warnings.
#pragma once

#include <optional>
#include <string>

#include "app/progress.hpp"
#include "infer/model/network_module.hpp"

namespace CLI {
class App;  // <CLI/CLI.hpp>, which the sources that add the options include
}  // namespace CLI

namespace radar4d::app {

// Adds --threads and --device to `command`, parsed into `run`.
void add_run_options(CLI::App& command, infer::RunOptions& run);

// Adds --threshold T|argmax to `command`: the person decision threshold to use instead of the
// checkpoint's (infer/model/checkpoint.hpp), or argmax to ignore it. Parsed into `threshold`
// and `argmax_only` (a number outside (0, 1) is refused when parsing).
void add_threshold_option(CLI::App& command, std::optional<double>& threshold, bool& argmax_only);

// Connects run.progress to a progress bar of `what` counting `unit` (made at the first report,
// when the total is known) and run.notice to warnings, for as long as it lives; finish() ends
// the bar. Not copyable: the callbacks point at it.
class RunReporter {
 public:
  RunReporter(infer::RunOptions& run, std::string what, std::string unit);
  ~RunReporter();
  RunReporter(const RunReporter&) = delete;
  RunReporter& operator=(const RunReporter&) = delete;
  void finish();

 private:
  infer::RunOptions& run_;
  std::string what_;
  std::string unit_;
  std::optional<Progress> bar_;
};

}  // namespace radar4d::app
