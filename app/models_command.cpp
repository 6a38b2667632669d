// radar4d models [--json] [--width W]: the TMVA4D variants with their input frames and
// trainable parameter counts (counted on freshly built networks, one at a time), and
// radar4d models import|export|show: PyTorch state_dict interchange and checkpoint summaries
// (infer/model/checkpoint.hpp has the formats).
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "infer/model/network_module.hpp"
#include "infer/model/variants.hpp"

namespace radar4d::app {
namespace {

struct ModelsOptions {
  bool json = false;
  double width = 1.0;
  infer::ImportRequest import;
  std::string checkpoint;  // export and show
  std::string export_out;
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

// "tmva4d-cnn-5, width 1, 5 frames: 401 tensors, 7,723,650 trainable parameters"
std::string summary_line(const infer::CheckpointSummary& summary) {
  char width[32];
  std::snprintf(width, sizeof width, "%g", summary.width);
  return summary.variant + ", width " + width + ", " + std::to_string(summary.frames) +
         (summary.frames == 1 ? " frame: " : " frames: ") + std::to_string(summary.tensors) + " tensors, " +
         with_thousands(summary.parameters) + " trainable parameters";
}

int run_import(const ModelsOptions& options) {
  infer::tmva4d_variant(options.import.variant);  // bad options fail before the networks load
  infer::scaled_channels(128, options.import.width);
  const infer::CheckpointSummary summary = infer::network_module().import_state_dict(options.import);
  std::printf("imported %s → %s\n", summary_line(summary).c_str(), options.import.out.string().c_str());
  return 0;
}

int run_export(const ModelsOptions& options) {
  const infer::CheckpointSummary summary =
      infer::network_module().export_state_dict(options.checkpoint, options.export_out);
  std::printf("exported %s → %s\n", summary_line(summary).c_str(), options.export_out.c_str());
  return 0;
}

int run_show(const ModelsOptions& options) {
  const infer::CheckpointSummary summary = infer::network_module().describe_checkpoint(options.checkpoint);
  std::printf("%s\n%s\n", summary_line(summary).c_str(), summary.meta.dump(2).c_str());
  return 0;
}

}  // namespace

Command add_models_command(CLI::App& app) {
  auto options = std::make_shared<ModelsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "models",
      "List the TMVA4D variants with their input frames and trainable parameters; import, export or show checkpoints");
  cmd->add_flag("--json", options->json, "Print a JSON list of {name, frames, width, parameters}");
  cmd->add_option("--width", options->width, "Width multiplier of the 128-filter layers, in (0, 4]")
      ->capture_default_str();
  cmd->require_subcommand(0, 1);

  CLI::App* import_cmd =
      cmd->add_subcommand("import", "Turn a PyTorch state_dict (saved with torch.save) into a native checkpoint");
  import_cmd
      ->add_option("state_dict", options->import.state_dict,
                   "The state_dict file (a plain dict, or one under \"state_dict\")")
      ->required();
  import_cmd->add_option("--model", options->import.variant, "The variant it belongs to, e.g. tmva4d-cnn-5")
      ->required();
  import_cmd->add_option("--width", options->import.width, "Its width multiplier, in (0, 4]")->capture_default_str();
  import_cmd
      ->add_option("--convlstm-time-padding", options->import.convlstm_time_padding,
                   "tmva4d-convlstm: time padding of its 3D blocks, 0 or 1")
      ->capture_default_str();
  import_cmd->add_option("--out", options->import.out, "The native checkpoint to write")->required();

  CLI::App* export_cmd =
      cmd->add_subcommand("export", "Turn a native checkpoint into a plain state_dict that Python's torch.load reads");
  export_cmd->add_option("checkpoint", options->checkpoint, "The native checkpoint")->required();
  export_cmd->add_option("--out", options->export_out, "The state_dict file to write")->required();

  CLI::App* show_cmd = cmd->add_subcommand("show", "Print a checkpoint's variant, size and metadata");
  show_cmd->add_option("checkpoint", options->checkpoint, "The native checkpoint")->required();

  return [options, cmd, import_cmd, export_cmd, show_cmd]() {
    // --json falls through from import/export/show to `models`, where it would be ignored.
    const bool checkpoint_command = import_cmd->parsed() || export_cmd->parsed() || show_cmd->parsed();
    if (checkpoint_command && cmd->count("--json") > 0) {
      throw UsageError("--json applies to the variant list only, not to models import, export or show");
    }
    if (import_cmd->parsed()) return run_import(*options);
    if (export_cmd->parsed()) return run_export(*options);
    if (show_cmd->parsed()) return run_show(*options);
    return run_models(*options);
  };
}

}  // namespace radar4d::app
