// The PNG plumbing that labels.png, thermal.png and camera.png share: checked reading (the file
// exists, is a PNG of the expected bit depth and colour type, every chunk whole with a good CRC,
// before any decoding) and atomic writing at a pinned compression level. The file formats
// themselves (what a sample means) live in label_png and image_png.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

#include "core/image.hpp"

namespace radar4d::infer {

struct Gray16Pixels {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint16_t> samples;  // row-major
};

struct Gray8Pixels {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> samples;  // row-major
};

// zlib levels, pinned so the bytes do not follow OpenCV's default. Mostly flat images (labels,
// colour) shrink well at the default; sensor noise does not compress, so noisy images take the
// fast level (a 640×512 thermal image: 307 kB in 11 ms at level 1, 302 kB in 52 ms at 6).
inline constexpr int kPngCompressionDefault = 6;
inline constexpr int kPngCompressionFast = 1;

// A 16-bit single-channel (grayscale) PNG of width × height samples, written to a temporary
// name and renamed into place. std::invalid_argument (naming the file) when the sizes and the
// sample count disagree or the image is empty.
void write_gray16_png(const std::filesystem::path& file, int width_px, int height_px,
                      std::span<const std::uint16_t> samples, int compression_level = kPngCompressionDefault);

// InputError naming the file when it is missing, not a regular file, not a PNG, truncated or
// corrupt, or not 16-bit single-channel. `what` names the image the caller expects in the
// messages ("label image").
Gray16Pixels read_gray16_png(const std::filesystem::path& file, std::string_view what);

// The PNG signature and every chunk (whole, with a good CRC) up to IEND: checked before libpng
// sees the bytes, because libpng prints its own complaint on stderr on top of our error.
// InputError naming `file`.
void check_png_structure(const std::filesystem::path& file, std::span<const unsigned char> bytes);

// The bytes of a PNG file of any pixel format whose structure check_png_structure() accepts,
// for copying a recorded image as it is; InputError naming the file otherwise.
std::vector<unsigned char> read_png_file_checked(const std::filesystem::path& file);

// An 8-bit single-channel PNG (e.g. a mask, person 255), as write_gray16_png.
void write_gray8_png(const std::filesystem::path& file, int width_px, int height_px, std::span<const std::uint8_t> samples,
                     int compression_level = kPngCompressionDefault);
// InputError as read_gray16_png's when the file is not an 8-bit single-channel PNG (masks).
Gray8Pixels read_gray8_png(const std::filesystem::path& file, std::string_view what);

// An 8-bit RGB PNG, written atomically; std::invalid_argument as above.
void write_rgb8_png_pixels(const std::filesystem::path& file, const Rgb8Image& image);

// InputError as above when the file is not an 8-bit RGB (3-channel) PNG.
Rgb8Image read_rgb8_png_pixels(const std::filesystem::path& file, std::string_view what);

}  // namespace radar4d::infer
