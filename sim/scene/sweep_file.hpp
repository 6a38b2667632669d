// Sweep files for `radar4d stress` (scene-format.md, "Sweep files"): a base scene and the
// parameters to vary. Each `vary` entry names a key path into the base scene
// ("people[0].position_m[0]": map keys and sequence indices) and either the `values` to put
// there (any YAML: numbers, strings, lists) or `take`, the numbers of leading items of a list to
// keep (a people count). `label` names the axis in the report; `shown` optionally gives, per
// value, the number the report plots (e.g. the ego speed a trajectory end point gives). Several
// entries make a grid: every combination, the first entry varying slowest. Every point is checked
// as a scene when the sweep is loaded, so a bad value fails before anything runs.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/scene/scene_loader.hpp"

namespace radar4d::sim {

struct SweepAxis {
  std::string key;
  std::string label;                // the key when the file gives none
  std::vector<std::string> shown;   // per value, as the report prints it
  std::vector<double> plotted;      // per value, the x of the plots (its index when not numeric)
};

struct SweepPoint {
  std::vector<std::size_t> value_index;  // per axis
  std::string scene_yaml;                // the base scene with this point's values
};

struct Sweep {
  std::filesystem::path file;
  std::filesystem::path base;  // the base scene file
  std::optional<int> frames;   // per point; default the base scene's
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;
};

// InputError naming the sweep file and line (or the base scene's) for bad input: an unknown key,
// a key path the base scene lacks, a value the scene loader rejects, no values, more than 1000
// points.
Sweep load_sweep(const std::string& file, const SceneLoadOptions& options = {});

// Whether `file` reads as a sweep (a YAML map with `base` and `vary`) rather than a scene; false
// for anything unreadable, which the scene loader then reports.
bool is_sweep_file(const std::string& file);

// Point `p`'s values, "distance_m = 20, action = lie", and the point as messages name it,
// "distance.yaml, point 3 (distance_m = 20)".
std::string point_values(const Sweep& sweep, std::size_t p);
std::string point_label(const Sweep& sweep, std::size_t p);

}  // namespace radar4d::sim
