// Colormaps and fixed color scales. Ranges are fixed (never normalised per frame), so a value
// has the same color in every frame, figure and golden image.
//
// viridis and inferno: matplotlib's 256-entry tables (van der Walt & Smith, CC0), each entry
// rounded to 8 bits (the tables OpenCV 4.6's COLORMAP_VIRIDIS / COLORMAP_INFERNO produce);
// a fraction t picks entry round(255 t). The diverging map interpolates ColorBrewer's 11-class
// RdBu linearly, blue (t = 0) through near-white (247, 247, 247 at t = 0.5) to red (t = 1).
// White-hot is grey round(255 t).
#pragma once

#include <string>

#include "render/color.hpp"

namespace radar4d::render {

enum class Colormap { kViridis, kInferno, kDiverging, kWhiteHot };

// t is clamped to [0, 1]; NaN counts as 0.
Rgb8 map_color(Colormap map, double t);
std::string colormap_name(Colormap map);  // "viridis", "inferno", "diverging", "white-hot"

inline constexpr double kPowerMinDb = 10.0;
inline constexpr double kPowerMaxDb = 60.0;
inline constexpr double kDopplerMaxMps = 3.0;

// A colormap over a fixed value range: min_value maps to t = 0, max_value to t = 1, values
// outside are clamped.
struct ColorScale {
  Colormap map = Colormap::kViridis;
  double min_value = 0.0;
  double max_value = 1.0;
  std::string unit;  // for colorbar labels: "dB", "m/s"

  double fraction(double value) const;
  Rgb8 operator()(double value) const { return map_color(map, fraction(value)); }
};

// Radar power in dB with viridis over [min_db, max_db].
ColorScale power_scale(double min_db = kPowerMinDb, double max_db = kPowerMaxDb);
// Doppler (range rate, m/s; negative approaching = blue, receding = red) over ±max_abs_mps.
ColorScale doppler_scale(double max_abs_mps = kDopplerMaxMps);

// Relative luminance (Rec. 709 weights on linearised sRGB), in [0, 1].
double relative_luminance(Rgb8 color);

}  // namespace radar4d::render
