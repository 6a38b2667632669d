#include "infer/io/image_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "infer/io/png_codec.hpp"

namespace radar4d::infer {

void write_rgb8_png(const std::filesystem::path& file, const Rgb8Image& image) { write_rgb8_png_pixels(file, image); }

Rgb8Image read_rgb8_png(const std::filesystem::path& file) { return read_rgb8_png_pixels(file, "color image"); }

std::vector<std::uint16_t> temperature_counts(const TemperatureImage& image) {
  std::vector<std::uint16_t> counts(image.kelvin.size());
  for (size_t i = 0; i < counts.size(); ++i) {
    const double kelvin = image.kelvin[i];
    if (!std::isfinite(kelvin)) {
      throw std::invalid_argument("temperature image pixel " + std::to_string(i) + " is not finite");
    }
    const double count = std::round(kelvin / kThermalPngKelvinPerCount);
    counts[i] = static_cast<std::uint16_t>(std::clamp(count, 0.0, 65535.0));
  }
  return counts;
}

void write_temperature_counts_png(const std::filesystem::path& file, int width_px, int height_px,
                                  const std::vector<std::uint16_t>& counts) {
  write_gray16_png(file, width_px, height_px, counts, kPngCompressionFast);
}

void write_temperature_png(const std::filesystem::path& file, const TemperatureImage& image) {
  if (image.width_px <= 0 || image.height_px <= 0 ||
      image.kelvin.size() != static_cast<size_t>(image.width_px) * static_cast<size_t>(image.height_px)) {
    throw std::invalid_argument("temperature image of " + std::to_string(image.width_px) + "x" +
                                std::to_string(image.height_px) + " px holds " + std::to_string(image.kelvin.size()) +
                                " values, cannot write " + file.string());
  }
  std::vector<std::uint16_t> counts;
  try {
    counts = temperature_counts(image);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + ", cannot write " + file.string());
  }
  write_temperature_counts_png(file, image.width_px, image.height_px, counts);
}

TemperatureImage read_temperature_png(const std::filesystem::path& file) {
  const Gray16Pixels pixels = read_gray16_png(file, "temperature image");
  TemperatureImage image(pixels.width_px, pixels.height_px);
  for (size_t i = 0; i < pixels.samples.size(); ++i) {
    image.kelvin[i] = static_cast<float>(pixels.samples[i] * kThermalPngKelvinPerCount);
  }
  return image;
}

}  // namespace radar4d::infer
