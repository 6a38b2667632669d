// The raw sensor outputs of one simulated run, as `radar4d simulate` writes them (and the golden
// harness, which pins the Embree ISA and the thread count): DIR/scene.yaml (the scene as
// resolved) and per frame DIR/frames/<000000>/ radar.pcd, camera.png, thermal.png, labels.png
// and frame.json; and, on request, the same run as a ROS 1 bag (app/simulation_bag.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "app/simulation_bag.hpp"

namespace radar4d::app {

struct SimulationRequest {
  std::string scene;                   // the scene file (named in messages when scene_text is given)
  std::string scene_text;              // when not empty, the scene itself (a sweep point), read as
  std::filesystem::path scene_base_dir;  // if it were a file in this folder
  std::filesystem::path out;           // the output folder (created)
  std::optional<int> frames;           // default: the scene's
  std::optional<std::uint64_t> seed;   // default: the scene's
  int threads = 0;                     // 0: all cores
  bool ascii = false;                  // ASCII instead of binary PCD
  std::string embree_isa;              // "" = the best this CPU has; "avx2" for goldens
  bool progress = true;                // a progress bar (terminal) or log lines
  std::optional<SimulationBagOptions> rosbag;  // also record the run as a ROS 1 bag
};

// Reads and checks the scene before anything is written, then simulates and writes every
// frame. Returns the exit code (0); InputError for bad input, UsageError when the output folder
// cannot be made.
int write_simulation(const SimulationRequest& request);

}  // namespace radar4d::app
