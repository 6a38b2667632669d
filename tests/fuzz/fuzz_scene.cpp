// libFuzzer target: the scene loader (sim/scene/scene_loader.hpp), YAML text as a scene file
// holds it, paths resolved against the fuzz folder and the repository's assets. A scene it
// accepts must also accept its own resolved form (what `simulate` writes as scene.resolved.yaml)
// and resolve that to the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/scene/scene_loader.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const radar4d::fuzz::FuzzFolder folder;
  static const radar4d::sim::SceneLoadOptions options{std::filesystem::path(RADAR4D_SOURCE_DIR) / "assets"};
  const std::string text(reinterpret_cast<const char*>(data), size);
  radar4d::fuzz::expect_input_errors_only([&] {
    const auto scene = radar4d::sim::load_scene_from_text(text, "fuzz.yaml", folder.path(), options);
    const std::string resolved = radar4d::sim::resolved_scene_yaml(scene);
    try {
      const auto again = radar4d::sim::load_scene_from_text(resolved, "resolved.yaml", folder.path(), options);
      if (radar4d::sim::resolved_scene_yaml(again) != resolved) __builtin_trap();
    } catch (const radar4d::InputError&) {
      __builtin_trap();  // the loader refused what it wrote itself
    }
  });
  return 0;
}
