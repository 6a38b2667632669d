// Where the built-in scene and the shipped model are: the scene library and assets of the
// source tree (the binary's build tree) or of an installation (PREFIX/share/radar4d).
#pragma once

#include <filesystem>

namespace radar4d::app {

// Relative to the data root.
inline constexpr const char* kDefaultSceneName = "scenes/demo/mine_dust_walk.yaml";
inline constexpr const char* kShippedModelName = "assets/models/default/model.ckpt";

// The first of: $RADAR4D_DATA_DIR; the folder above the executable's (build/radar4d in the
// source tree); PREFIX/share/radar4d beside PREFIX/bin/radar4d; the source tree the binary was
// configured from; that holds `relative`. UsageError listing where it looked when none does.
std::filesystem::path find_data_file(const std::filesystem::path& relative, const char* what);

inline std::filesystem::path default_scene_file() { return find_data_file(kDefaultSceneName, "the built-in scene"); }
inline std::filesystem::path shipped_model_file() {
  return find_data_file(kShippedModelName, "the shipped model (pass --checkpoint)");
}

}  // namespace radar4d::app
