// A float's bit pattern and back, for tests that compare values exactly (−0, denormals, NaN
// payloads included).
#pragma once

#include <cstdint>
#include <cstring>

namespace radar4d::testing {

inline std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, 4);
  return b;
}

inline float from_bits(std::uint32_t b) {
  float v;
  std::memcpy(&v, &b, 4);
  return v;
}

}  // namespace radar4d::testing
