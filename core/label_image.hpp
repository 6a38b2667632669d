// A ground-truth person-id image: per pixel the id of the person seen through it (person
// index + 1, the same id as a radar point's `instance`), 0 for background. Plain data shared
// by the simulator (which renders it) and infer/ (which reads and writes labels.png).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace radar4d {

struct LabelImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint16_t> ids;  // row-major: ids[v * width_px + u], u right, v down

  LabelImage() = default;
  LabelImage(int width, int height)
      : width_px(width), height_px(height), ids(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0) {}

  std::uint16_t at(int u_px, int v_px) const { return ids[index(u_px, v_px)]; }
  std::uint16_t& at(int u_px, int v_px) { return ids[index(u_px, v_px)]; }
  bool contains(int u_px, int v_px) const { return u_px >= 0 && v_px >= 0 && u_px < width_px && v_px < height_px; }

 private:
  std::size_t index(int u_px, int v_px) const {
    return static_cast<std::size_t>(v_px) * static_cast<std::size_t>(width_px) + static_cast<std::size_t>(u_px);
  }
};

}  // namespace radar4d
