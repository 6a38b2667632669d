// How a thermal image is shown (radar-model.md, "Cameras and the thermal proxy"): a fixed
// temperature span mapped linearly onto grey, white-hot, never a per-frame automatic gain, so
// the same temperature is the same grey in every frame, figure and golden image. The simulator's
// tests and render/'s thermal panel use this one function.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace radar4d {

inline constexpr double kThermalSpanMinC = 10.0;
inline constexpr double kThermalSpanMaxC = 40.0;
inline constexpr double kZeroCelsiusK = 273.15;

// 0 at span_min_c and below, 255 at span_max_c and above, linear in between, rounded to the
// nearest level (a span of 30 K gives 8.5 levels per kelvin). A NaN shows black.
inline std::uint8_t thermal_display_grey(double temperature_c, double span_min_c = kThermalSpanMinC,
                                         double span_max_c = kThermalSpanMaxC) {
  const double fraction = (temperature_c - span_min_c) / (span_max_c - span_min_c);
  if (!(fraction > 0.0)) return 0;
  return static_cast<std::uint8_t>(std::lround(255.0 * std::min(fraction, 1.0)));
}

}  // namespace radar4d
