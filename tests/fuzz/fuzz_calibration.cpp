// libFuzzer target: the radar→thermal calibration file (infer/io/calibration_file.hpp). What it
// accepts must write back and read back to the same calibration.
#include <cstddef>
#include <cstdint>

#include "infer/io/calibration_file.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const radar4d::fuzz::FuzzFolder folder;
  const auto file = folder.write("calibration.yaml", data, size);
  radar4d::fuzz::expect_input_errors_only([&] {
    const auto calibration = radar4d::infer::read_calibration_file(file);
    const std::string text = radar4d::infer::calibration_yaml(calibration);
    const auto again = radar4d::infer::read_calibration_file(folder.write("written.yaml", text));
    if (radar4d::infer::calibration_yaml(again) != text) __builtin_trap();
  });
  return 0;
}
