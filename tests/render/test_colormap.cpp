// Colormaps: the published endpoints, monotonic luminance for the sequential maps, a diverging
// map dark-blue → white → dark-red, and fixed (never per-frame) scales.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/colormap.hpp"

namespace radar4d::render {
namespace {

TEST(Colormap, EndpointsAreMatplotlibs) {
  EXPECT_EQ(map_color(Colormap::kViridis, 0.0), (Rgb8{68, 1, 84}));
  EXPECT_EQ(map_color(Colormap::kViridis, 1.0), (Rgb8{253, 231, 37}));
  EXPECT_EQ(map_color(Colormap::kViridis, 0.5), (Rgb8{33, 145, 140}));  // entry 128
  EXPECT_EQ(map_color(Colormap::kInferno, 0.0), (Rgb8{0, 0, 4}));
  EXPECT_EQ(map_color(Colormap::kInferno, 1.0), (Rgb8{252, 255, 164}));
  EXPECT_EQ(map_color(Colormap::kWhiteHot, 0.0), (Rgb8{0, 0, 0}));
  EXPECT_EQ(map_color(Colormap::kWhiteHot, 1.0), (Rgb8{255, 255, 255}));
  EXPECT_EQ(map_color(Colormap::kDiverging, 0.5), (Rgb8{247, 247, 247}));
  EXPECT_EQ(map_color(Colormap::kDiverging, 0.0), (Rgb8{5, 48, 97}));
  EXPECT_EQ(map_color(Colormap::kDiverging, 1.0), (Rgb8{103, 0, 31}));
}

// CIE L* from relative luminance.
double lightness(Rgb8 c) {
  const double y = relative_luminance(c);
  const double f = y > 216.0 / 24389.0 ? std::cbrt(y) : (24389.0 / 27.0 * y + 16.0) / 116.0;
  return 116.0 * f - 16.0;
}

// viridis and inferno are uniform in CAM02-UCS lightness; rounded to 8 bits their CIE L* may dip
// by a fraction of a unit between neighbours (viridis entries 95, 113, 130, 146), never more, and
// rises over every 4 entries.
TEST(Colormap, SequentialMapsRiseInLightness) {
  for (Colormap map : {Colormap::kViridis, Colormap::kInferno, Colormap::kWhiteHot}) {
    for (int i = 0; i + 1 < 256; ++i) {
      const double here = lightness(map_color(map, i / 255.0)), next = lightness(map_color(map, (i + 1) / 255.0));
      EXPECT_GT(next, here - 0.2) << colormap_name(map) << " entry " << i;
      if (i + 4 < 256) {
        EXPECT_GT(lightness(map_color(map, (i + 4) / 255.0)), here) << colormap_name(map) << " entry " << i;
      }
    }
    EXPECT_GT(lightness(map_color(map, 1.0)) - lightness(map_color(map, 0.0)), 70.0) << colormap_name(map);
  }
}

TEST(Colormap, DivergingRisesToWhiteThenFalls) {
  double previous = -1.0;
  for (int i = 0; i <= 100; ++i) {
    const double y = relative_luminance(map_color(Colormap::kDiverging, i / 200.0));
    EXPECT_GE(y, previous) << i;
    previous = y;
  }
  for (int i = 101; i <= 200; ++i) {
    const double y = relative_luminance(map_color(Colormap::kDiverging, i / 200.0));
    EXPECT_LE(y, previous) << i;
    previous = y;
  }
  const Rgb8 low = map_color(Colormap::kDiverging, 0.1), high = map_color(Colormap::kDiverging, 0.9);
  EXPECT_GT(low.b, low.r);
  EXPECT_GT(high.r, high.b);
}

TEST(Colormap, FractionsAreClampedAndNanIsTheLowEnd) {
  EXPECT_EQ(map_color(Colormap::kViridis, -3.0), map_color(Colormap::kViridis, 0.0));
  EXPECT_EQ(map_color(Colormap::kViridis, 7.0), map_color(Colormap::kViridis, 1.0));
  EXPECT_EQ(map_color(Colormap::kViridis, std::numeric_limits<double>::quiet_NaN()), map_color(Colormap::kViridis, 0.0));
}

TEST(ColorScale, PowerAndDopplerUseFixedRanges) {
  const ColorScale power = power_scale();
  EXPECT_EQ(power.min_value, 10.0);
  EXPECT_EQ(power.max_value, 60.0);
  EXPECT_EQ(power(10.0), map_color(Colormap::kViridis, 0.0));
  EXPECT_EQ(power(60.0), map_color(Colormap::kViridis, 1.0));
  EXPECT_EQ(power(35.0), map_color(Colormap::kViridis, 0.5));
  EXPECT_EQ(power(95.0), power(60.0));
  EXPECT_EQ(power(-5.0), power(10.0));

  const ColorScale doppler = doppler_scale();
  EXPECT_EQ(doppler(0.0), (Rgb8{247, 247, 247}));
  EXPECT_EQ(doppler(-3.0), map_color(Colormap::kDiverging, 0.0));  // approaching: blue
  EXPECT_EQ(doppler(3.0), map_color(Colormap::kDiverging, 1.0));   // receding: red
  EXPECT_EQ(doppler(-9.0), doppler(-3.0));
  EXPECT_EQ(doppler_scale(1.5)(1.5), doppler(3.0));

  EXPECT_THROW(power_scale(20, 20), std::invalid_argument);
  EXPECT_THROW(doppler_scale(0), std::invalid_argument);
}

}  // namespace
}  // namespace radar4d::render
