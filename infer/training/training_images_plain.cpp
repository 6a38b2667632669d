// training_images.hpp for the infer-only build (RADAR4D_INFER_ONLY), which has no image library:
// masks through the library-free PNG encoder (infer/io/png_stored.hpp; same pixels as the full
// build's, larger files), and no curves.png — the run's log.csv holds the same numbers.
#include <spdlog/spdlog.h>

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/atomic_file.hpp"
#include "infer/io/png_stored.hpp"
#include "infer/training/training_images.hpp"

namespace radar4d::infer {

void write_mask_png(const std::filesystem::path& file, GridShape shape, std::span<const std::uint8_t> mask) {
  if (mask.size() != static_cast<std::size_t>(shape.rows) * static_cast<std::size_t>(shape.cols) || mask.empty()) {
    throw std::invalid_argument("write_mask_png: " + file.string() + ": the mask does not have its size");
  }
  std::vector<std::uint8_t> gray(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) gray[i] = mask[i] != 0 ? 255 : 0;
  const std::vector<std::uint8_t> png = encode_png_stored(shape.cols, shape.rows, 1, gray);
  write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

void write_training_curves(const std::filesystem::path& file, const std::vector<CurvePoint>&,
                           const std::vector<CurvePoint>&, const std::vector<CurvePoint>&) {
  static bool said = false;
  if (!said) spdlog::info("infer-only build: {} is not drawn (no image library); log.csv has the curves", file.string());
  said = true;
}

}  // namespace radar4d::infer
