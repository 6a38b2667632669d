// radar4d models [--json] [--width W]: the TMVA4D variants with their input frames and
// trainable parameter counts (counted on freshly built networks, one at a time).
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/commands.hpp"
#include "infer/model/network_module.hpp"
#include "infer/model/variants.hpp"

namespace radar4d::app {
namespace {

struct ModelsOptions {
  bool json = false;
  double width = 1.0;
};

// 132771458 → "132,771,458"
std::string with_thousands(std::int64_t n) {
  std::string digits = std::to_string(n);
  std::string out;
  const int lead = static_cast<int>(digits.size()) % 3;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (static_cast<int>(i) - lead) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

int run_models(const ModelsOptions& options) {
  infer::scaled_channels(128, options.width);  // rejects a bad width before any work
  const infer::NetworkModule& networks = infer::network_module();
  nlohmann::json list = nlohmann::json::array();
  if (!options.json) std::printf("%-27s %6s %6s %16s\n", "name", "frames", "width", "parameters");
  for (const infer::VariantInfo& v : infer::tmva4d_variants()) {
    const std::int64_t parameters = networks.trainable_parameters(v.name, options.width);
    if (options.json) {
      list.push_back({{"name", v.name}, {"frames", v.frames}, {"width", options.width}, {"parameters", parameters}});
    } else {
      std::printf("%-27s %6d %6g %16s\n", v.name.c_str(), v.frames, options.width, with_thousands(parameters).c_str());
      std::fflush(stdout);
    }
  }
  if (options.json) std::printf("%s\n", list.dump(2).c_str());
  return 0;
}

}  // namespace

Command add_models_command(CLI::App& app) {
  auto options = std::make_shared<ModelsOptions>();
  CLI::App* cmd = app.add_subcommand("models", "List the TMVA4D variants with their input frames and trainable parameters");
  cmd->add_flag("--json", options->json, "Print a JSON list of {name, frames, width, parameters}");
  cmd->add_option("--width", options->width, "Width multiplier of the 128-filter layers, in (0, 4]")
      ->capture_default_str();
  return [options]() { return run_models(*options); };
}

}  // namespace radar4d::app
