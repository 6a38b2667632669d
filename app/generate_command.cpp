// radar4d generate SCENE... --out DIR: a Dataset4d dataset, one sequence per scene
// (app/dataset_generation.hpp); `--shard K/N` makes a deterministic share of the frames and
// `--merge DIR` finishes a sharded dataset; `--resume` skips finished frames. ROS 1 bags are
// refused with a pointer to `radar4d project BAG`.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/bag_extraction.hpp"
#include "app/commands.hpp"
#include "app/dataset_generation.hpp"
#include "core/error.hpp"

namespace radar4d::app {
namespace {

struct GenerateOptions {
  std::vector<std::string> scenes;
  std::string out = "out/dataset";
  std::optional<int> frames;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> split_seed;
  std::string realization = "max-power";
  std::string split_ratios = "0.563,0.165,0.272";
  std::vector<std::string> stratify;
  std::string shard;
  std::string merge;
  bool resume = false;
  int threads = 0;
};

int run_generate(const GenerateOptions& options) {
  if (!options.merge.empty()) {
    if (!options.scenes.empty() || !options.shard.empty() || options.resume) {
      throw UsageError("--merge DIR takes no scenes, --shard or --resume");
    }
    return merge_dataset(options.merge);
  }
  // A bag is recorded data: its statistics are measured, where generate fixes them from the
  // sensor preset, so it goes through project rather than into a synthetic dataset.
  for (const std::string& scene : options.scenes) {
    if (looks_like_ros1_bag(scene)) {
      throw InputError(scene, 0,
                       "is a ROS 1 bag, i.e. recorded data: make its dataset with `radar4d project " + scene +
                           " --out DIR` (generate makes sequences from scene files)");
    }
  }
  GenerateRequest request;
  request.scenes = options.scenes;
  request.out = options.out;
  request.frames = options.frames;
  request.seed = options.seed;
  request.split_seed = options.split_seed.value_or(options.seed.value_or(0));
  const auto realization = infer::realization_from_string(options.realization);
  if (!realization) throw UsageError("--realization: unknown '" + options.realization + "'");
  request.realization = *realization;
  request.ratios = parse_split_ratios(options.split_ratios);
  request.stratify = options.stratify;
  if (!options.shard.empty()) std::tie(request.shard, request.shard_count) = parse_shard(options.shard);
  request.resume = options.resume;
  request.threads = options.threads;
  return generate_dataset(request);
}

}  // namespace

Command add_generate_command(CLI::App& app) {
  auto options = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "generate", "Make a Dataset4d dataset (five-view heatmaps, EA masks, thermal images) from scenes, one sequence per scene");
  cmd->add_option("scenes", options->scenes, "Scene files (YAML, version 1); each becomes a sequence named after its file. A sweep file (scene-format.md) gives one sequence per point, <sweep>-01, -02, ..., in one split group");
  cmd->add_option("--out", options->out, "Output folder; the dataset goes into OUT/Dataset4d")->capture_default_str();
  cmd->add_option("--frames", options->frames, "Frames per scene (default: each scene's; a sweep file's own frames: wins for its points)")->check(CLI::Range(1, 10000000));
  cmd->add_option("--seed", options->seed, "Run seed for every scene (default: each scene's)");
  cmd->add_option("--split-seed", options->split_seed, "Seed of the sequence-to-split assignment (default: --seed, else 0)");
  std::string names;
  for (const std::string& n : infer::realization_names()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--realization", options->realization, "Cell value: " + names)->capture_default_str();
  cmd->add_option("--split-ratios", options->split_ratios, "Train,Validation,Test fractions of the frames")
      ->capture_default_str();
  cmd->add_option("--stratify", options->stratify,
                  "Scene tags (e.g. action) whose every value is spread over the splits in the ratios, as far as its split groups allow");
  cmd->add_option("--shard", options->shard, "Make only share K of N of the frames (K/N); finish with --merge");
  cmd->add_flag("--resume", options->resume, "Skip frames a previous (interrupted) run finished");
  cmd->add_option("--merge", options->merge, "Write the indices and statistics of a dataset whose shards are all done");
  cmd->add_option("--threads", options->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  return [options]() { return run_generate(*options); };
}

}  // namespace radar4d::app
