// The built-in rigged humanoid: skeleton, skinned mesh and action clips, written as
// people/humanoid.glb (see assets/tools/README.md).
#pragma once

#include <filesystem>

namespace assets {

// Writes <dir>/humanoid.glb; false (with a message on stderr) when it cannot.
bool write_humanoid(const std::filesystem::path& dir);

}  // namespace assets
