// libFuzzer target: the .npy reader (infer/dataset/npy.hpp), both dtypes the datasets use.
#include <cstddef>
#include <cstdint>

#include "infer/dataset/npy.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const radar4d::fuzz::FuzzFolder folder;
  const auto file = folder.write("input.npy", data, size);
  radar4d::fuzz::expect_input_errors_only([&] {
    const auto array = radar4d::infer::read_npy_f8(file);
    // A read array is whole: as many values as its shape says.
    if (array.values.size() != array.size()) __builtin_trap();
  });
  radar4d::fuzz::expect_input_errors_only([&] {
    const auto array = radar4d::infer::read_npy_f4(file);
    if (array.values.size() != array.size()) __builtin_trap();
  });
  return 0;
}
