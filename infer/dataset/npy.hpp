// NumPy .npy files, the storage of every Dataset4d heatmap and annotation: version 1.0 header,
// little-endian, C order, written with xtensor (xt::dump_npy) so NumPy reads them as they are.
// The one place that owns the format. Readers check the header, the dtype, the shape and the
// size of the data before trusting any of them.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

namespace radar4d::infer {

template <typename T>
struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<T> values;  // C order

  std::size_t size() const {
    std::size_t n = 1;
    for (std::size_t d : shape) n *= d;
    return n;
  }
};

// `<f8` (double) and `<f4` (float) arrays. std::invalid_argument when values and shape disagree;
// written to a temporary name and renamed into place.
void write_npy(const std::filesystem::path& file, const std::vector<std::size_t>& shape, const std::vector<double>& values);
void write_npy(const std::filesystem::path& file, const std::vector<std::size_t>& shape, const std::vector<float>& values);

// InputError naming the file when it is missing, not an .npy file, of another dtype, in Fortran
// order, or when its data is shorter or longer than its header's shape says.
NpyArray<double> read_npy_f8(const std::filesystem::path& file);
NpyArray<float> read_npy_f4(const std::filesystem::path& file);

}  // namespace radar4d::infer
