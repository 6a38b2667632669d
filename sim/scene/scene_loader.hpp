// Loads and validates a scene file, version 1 (scene-format.md). Strict: an unknown key, a
// value of the wrong type, a missing file or an impossible value raises InputError naming the
// scene file and line. Meshes are checked for existence here and parsed later by the world.
#pragma once

#include <filesystem>
#include <string>

#include "sim/scene/scene.hpp"

namespace radar4d::sim {

struct SceneLoadOptions {
  // Where paths starting with "assets/" resolve; default_assets_dir() unless set.
  std::filesystem::path assets_dir;
};

// $RADAR4D_ASSETS_DIR when set; else PREFIX/share/radar4d/assets when the running executable is
// PREFIX/bin/<program> of an installation that has it; else the repository's assets/ folder
// this build came from.
std::filesystem::path default_assets_dir();

Scene load_scene(const std::string& file, const SceneLoadOptions& options = {});
Scene load_scene_from_text(const std::string& yaml_text, const std::string& file_for_messages,
                           const std::filesystem::path& base_dir, const SceneLoadOptions& options = {});

// The scene as resolved, every default filled in, as YAML that load_scene reads back.
std::string resolved_scene_yaml(const Scene& scene);

// The built-in rigged humanoid (assets/people/humanoid.glb): kBuiltinHumanoidHeight_m tall,
// origin on the ground under the pelvis, facing +x, with the clips stand, walk, run, crouch,
// lie, lie_prone, lie_side and climb. A person's height_m scales it uniformly.
std::filesystem::path builtin_humanoid_mesh(const std::filesystem::path& assets_dir);
inline constexpr double kBuiltinHumanoidHeight_m = 1.75;

}  // namespace radar4d::sim
