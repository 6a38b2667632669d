// The field environments (mine, car wash, construction tent, forest) and their props, written
// as environments/*.glb and props/*.glb (see assets/tools/README.md).
#pragma once

#include <filesystem>

namespace assets {

// Writes <root>/environments/{mine,carwash,tent,forest}.glb and <root>/props/*.glb; false (with
// a message on stderr) when it cannot.
bool write_environments(const std::filesystem::path& root);

}  // namespace assets
