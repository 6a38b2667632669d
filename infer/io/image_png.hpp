// The camera images as PNG files: camera.png (the color camera, 8-bit sRGB, 3 channels) and
// thermal.png (the thermal camera's apparent temperature, 16-bit single-channel at 0.01 K per
// count: count = round(kelvin × 100), radar-model.md "Cameras and the thermal proxy"). The one
// place that owns both formats. Writers go through a temporary name and rename into place.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/image.hpp"

namespace radar4d::infer {

// Kelvin per count of thermal.png: 0.01 K, so 0 K .. 655.35 K.
inline constexpr double kThermalPngKelvinPerCount = 0.01;

// std::invalid_argument when the image is empty or its size and byte count disagree.
void write_rgb8_png(const std::filesystem::path& file, const Rgb8Image& image);

// InputError naming the file when it is missing, is not a PNG, is truncated or corrupt, or is
// not 8-bit RGB (3 channels; an alpha channel, grayscale, palette or 16 bits are refused).
Rgb8Image read_rgb8_png(const std::filesystem::path& file);

// Temperatures outside what 16 bits hold are clamped: below 0 K to count 0, above 655.35 K to
// 65535 (no scene comes near either; the sky and a 1500 °C material would be the extremes).
// std::invalid_argument for an empty or inconsistent image or a non-finite temperature.
void write_temperature_png(const std::filesystem::path& file, const TemperatureImage& image);

// The temperatures (count × 0.01 K); InputError as above when the file is not a 16-bit
// single-channel PNG.
TemperatureImage read_temperature_png(const std::filesystem::path& file);

// The counts thermal.png holds (round(kelvin / 0.01), clamped as above), row-major: also the
// samples of the `mono16` thermal images `simulate --rosbag` records, so bag and PNG agree.
// std::invalid_argument for a non-finite temperature.
std::vector<std::uint16_t> temperature_counts(const TemperatureImage& image);

// A thermal PNG from counts already in that encoding (a recorded mono16 image), the same bytes
// write_temperature_png writes for the temperatures they stand for. std::invalid_argument as
// write_temperature_png's.
void write_temperature_counts_png(const std::filesystem::path& file, int width_px, int height_px,
                                  const std::vector<std::uint16_t>& counts);

}  // namespace radar4d::infer
