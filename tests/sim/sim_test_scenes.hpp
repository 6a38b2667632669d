// Builders for the small analytic scenes of the sim tests: a radar at the origin looking
// along +x, plates and walls at known places, written as YAML + OBJ into a temp folder.
#pragma once

#include <sstream>
#include <string>

#include "sim/scene/scene_loader.hpp"
#include "tests/support/test_support.hpp"

namespace radar4d::testing {

// Radar overrides that make power analytic: no speckle, no false alarms.
inline const char* kQuietRadar = "speckle: false, false_alarms: false";

// A scene with the radar at the origin (mount at the body origin, ego still) and the given
// world / people / ego / radar-override YAML fragments.
inline std::string scene_yaml(const std::string& world, const std::string& people = "",
                              const std::string& radar_overrides = kQuietRadar, const std::string& ego = "",
                              int frames = 1) {
  std::ostringstream s;
  s << "version: 1\nname: analytic\nseed: 11\nframes: " << frames << "\nframe_rate_hz: 10\n";
  s << "world:\n" << (world.empty() ? "  []\n" : world);
  if (!ego.empty()) s << "ego:\n" << ego;
  s << "sensors:\n  radar: {preset: hugin-a3, mount: {position_m: [0, 0, 0]}"
    << (radar_overrides.empty() ? "" : ", ") << radar_overrides << "}\n";
  if (!people.empty()) s << "people:\n" << people;
  return s.str();
}

inline sim::Scene load_test_scene(const TempDir& dir, const std::string& yaml) {
  write_text(dir / "scene.yaml", yaml);
  return sim::load_scene((dir / "scene.yaml").string());
}

}  // namespace radar4d::testing
