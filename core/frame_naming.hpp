// How output folders name frames: six-digit zero-padded counters (frames/000012/), the one
// place that fixes it (spec README, "Output layouts").
#pragma once

#include <cstdio>
#include <string>

namespace radar4d {

inline std::string frame_folder_name(int frame) {
  char name[16];
  std::snprintf(name, sizeof name, "%06d", frame);
  return name;
}

}  // namespace radar4d
