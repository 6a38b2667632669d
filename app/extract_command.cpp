// radar4d extract BAG... --out DIR: recorded ROS 1 bags into PCD files and images per sequence,
// named by timestamp (app/bag_extraction.hpp), the layout `radar4d project` reads.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/bag_extraction.hpp"
#include "app/commands.hpp"

namespace radar4d::app {
namespace {

struct ExtractOptions {
  std::vector<std::string> bags;
  std::string out = "out/extract";
  std::function<void(BagExtractionRequest&)> topics;
};

int run_extract(const ExtractOptions& options) {
  BagExtractionRequest request;
  for (const std::string& bag : options.bags) request.bags.emplace_back(bag);
  request.out = options.out;
  options.topics(request);
  for (const ExtractedSequence& s : extract_bags(request)) {
    std::printf("%s: %zu frames, %zu with a thermal image, %s -> %s\n", s.name.c_str(), s.frames, s.frames_with_thermal,
                s.calibration ? "calibration.yaml from camera_info and /tf_static" : "no calibration (project with --calib)",
                s.folder.string().c_str());
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

Command add_extract_command(CLI::App& app) {
  auto options = std::make_shared<ExtractOptions>();
  CLI::App* cmd = app.add_subcommand(
      "extract", "Extract recorded ROS 1 bags into PCD files and images per sequence, named by timestamp (for project)");
  cmd->add_option("bags", options->bags, "ROS 1 bags (.bag); each becomes a sequence named after its file")->required();
  cmd->add_option("--out", options->out, "Output folder: one folder per bag")->capture_default_str();
  options->topics = add_bag_topic_options(*cmd, true);
  return [options]() { return run_extract(*options); };
}

}  // namespace radar4d::app
