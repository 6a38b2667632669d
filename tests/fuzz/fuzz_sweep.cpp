// libFuzzer target: the sweep loader (sim/scene/sweep_file.hpp). The input is the sweep file; its
// base scene `base.yaml`, beside it in the fuzz folder, is the small valid scene of the seed
// corpus (corpus/base.yaml), so mutations reach the key paths, values and point expansion.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/scene/sweep_file.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

namespace {

const radar4d::fuzz::FuzzFolder& folder_with_base_scene() {
  static const radar4d::fuzz::FuzzFolder folder;
  static const bool written = [] {
    std::ifstream in(std::filesystem::path(RADAR4D_SOURCE_DIR) / "tests/fuzz/corpus/base.yaml");
    std::stringstream text;
    text << in.rdbuf();
    folder.write("base.yaml", text.str());
    return true;
  }();
  (void)written;
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& folder = folder_with_base_scene();
  static const radar4d::sim::SceneLoadOptions options{std::filesystem::path(RADAR4D_SOURCE_DIR) / "assets"};
  const auto file = folder.write("sweep.yaml", data, size);
  radar4d::fuzz::expect_input_errors_only([&] {
    const auto sweep = radar4d::sim::load_sweep(file.string(), options);
    for (std::size_t p = 0; p < sweep.points.size(); ++p) {
      (void)radar4d::sim::point_label(sweep, p);
    }
  });
  return 0;
}
