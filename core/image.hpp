// Camera images as plain data, shared by the simulator (which renders them), infer/ (which
// reads and writes camera.png and thermal.png) and render/ (which draws the panels): the color
// camera's 8-bit sRGB image and the thermal camera's apparent temperature image.
// Row-major, u right, v down, like LabelImage.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace radar4d {

// 8-bit sRGB-encoded color, 3 bytes per pixel in R, G, B order: rgb[3 * (v * width_px + u) + c].
struct Rgb8Image {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;

  Rgb8Image() = default;
  Rgb8Image(int width, int height)
      : width_px(width),
        height_px(height),
        rgb(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0) {}

  std::array<std::uint8_t, 3> at(int u_px, int v_px) const {
    const std::size_t i = index(u_px, v_px);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  void set(int u_px, int v_px, const std::array<std::uint8_t, 3>& color) {
    const std::size_t i = index(u_px, v_px);
    rgb[i] = color[0];
    rgb[i + 1] = color[1];
    rgb[i + 2] = color[2];
  }
  bool contains(int u_px, int v_px) const { return u_px >= 0 && v_px >= 0 && u_px < width_px && v_px < height_px; }

 private:
  std::size_t index(int u_px, int v_px) const {
    return 3 * (static_cast<std::size_t>(v_px) * static_cast<std::size_t>(width_px) + static_cast<std::size_t>(u_px));
  }
};

// Apparent (brightness) temperature per pixel in kelvin, as the thermal camera reports it:
// kelvin[v * width_px + u].
struct TemperatureImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<float> kelvin;

  TemperatureImage() = default;
  TemperatureImage(int width, int height, float fill_k = 0.0f)
      : width_px(width),
        height_px(height),
        kelvin(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill_k) {}

  float at(int u_px, int v_px) const { return kelvin[index(u_px, v_px)]; }
  float& at(int u_px, int v_px) { return kelvin[index(u_px, v_px)]; }
  bool contains(int u_px, int v_px) const { return u_px >= 0 && v_px >= 0 && u_px < width_px && v_px < height_px; }

 private:
  std::size_t index(int u_px, int v_px) const {
    return static_cast<std::size_t>(v_px) * static_cast<std::size_t>(width_px) + static_cast<std::size_t>(u_px);
  }
};

}  // namespace radar4d
