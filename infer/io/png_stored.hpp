// A PNG encoder that needs no library: 8-bit grayscale or RGB, the image data in stored
// (uncompressed) deflate blocks. For the infer-only build (RADAR4D_INFER_ONLY), which has no
// image library; files are larger than zlib's (a 128 × 128 mask: 16.8 kB) and any PNG reader
// decodes them. The full build writes PNGs with OpenCV (png_codec.hpp).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace radar4d::infer {

// `channels` 1 (grayscale) or 3 (RGB); `samples` row-major, width · height · channels bytes.
// std::invalid_argument for other channel counts, an empty image or a size mismatch.
std::vector<std::uint8_t> encode_png_stored(int width_px, int height_px, int channels,
                                            std::span<const std::uint8_t> samples);

}  // namespace radar4d::infer
