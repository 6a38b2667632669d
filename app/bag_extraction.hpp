// Recorded ROS 1 bags into the recorded-sequence layout `radar4d project` reads
// (infer/dataset/recorded_sequences.hpp): what `radar4d extract` does, and `radar4d project BAG`
// before projecting. One bag is one sequence, named after the file (run_07.bag → run_07):
//
//   OUT/<seq>/<stamp>.pcd             one PCD per radar cloud, named by its header stamp
//                                     (0000000000.000000000 form: app/bag_layout.hpp)
//   OUT/<seq>/thermal/<stamp>.png     the thermal image closest in time to that cloud
//   OUT/<seq>/labels/<stamp>.png      the label image closest in time (when the bag has labels)
//   OUT/<seq>/camera/<stamp>.png      the color image closest in time (when the bag has them)
//   OUT/<seq>/calibration.yaml        radar→thermal, from the thermal camera_info and /tf_static
//   OUT/<seq>/extraction.json         the bag, topics and per frame which messages were paired
//
// The PCDs keep the radar frame (points are projected by `project` with the calibration):
// clouds with an rcs field are written in radar4d's layout, others in the Sensrad driver's
// (RCS is then derived when projecting). Two passes: the first reads and checks every message;
// nothing is written before it is done, and the sequence folder is built under a temporary name
// and renamed into place.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/bag_layout.hpp"

namespace CLI {
class App;  // <CLI/CLI.hpp>, which the sources that add the options include
}  // namespace CLI

namespace radar4d::app {

struct BagExtractionRequest {
  std::vector<std::filesystem::path> bags;
  std::filesystem::path out;  // one folder per bag inside it
  BagTopics topics;           // thermal empty: radar only; labels or camera empty: not extracted
  // When false, a labels or camera topic the bag lacks is skipped (the defaults: real recordings
  // have no labels); when true (the user named it) its absence is an error.
  bool labels_required = false;
  bool camera_required = false;
  std::string thermal_info_topic;  // empty: camera_info_topic_for(topics.thermal)
  double max_pair_offset_ms = 50.0;  // an image further from a cloud than this is not its image
};

struct ExtractedSequence {
  std::string name;
  std::filesystem::path folder;
  std::size_t frames = 0;
  std::size_t frames_with_thermal = 0;
  bool calibration = false;
};

// InputError naming the bag (and topic) for a bag that cannot be read, lacks a requested topic,
// or holds a message this tool cannot use (a cloud without x, y and z, an image of an unknown
// encoding or inconsistent size, ...); UsageError when an output folder exists and is not empty,
// or two bags share a name.
std::vector<ExtractedSequence> extract_bags(const BagExtractionRequest& request);

// A regular file that starts as a ROS 1 bag does ("#ROSBAG V2.0"), whatever its name.
bool looks_like_ros1_bag(const std::filesystem::path& file);

// Registers --radar-topic, --thermal-topic, --thermal-info-topic, --labels-topic,
// --max-pair-offset-ms and, with `camera_images`, --camera-topic on `command` (extract; project
// leaves the color images out, it has no use for them); the returned function, called once the
// command line is parsed, fills a request from them (a topic the user named becomes required).
std::function<void(BagExtractionRequest&)> add_bag_topic_options(CLI::App& command, bool camera_images);

}  // namespace radar4d::app
