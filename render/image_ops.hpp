// CPU image helpers for the panels, in integer arithmetic so every machine gives the same
// bytes: conversions from the core image types, exact resizing, the darkened background of the
// radar panel, the thermal display, and the instance palette.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

#include "core/image.hpp"
#include "core/label_image.hpp"
#include "render/color.hpp"
#include "render/colormap.hpp"

namespace radar4d::render {

cv::Mat3b to_bgr(const Rgb8Image& image);

// Resizes without floating point: each output pixel averages (rounding half up) the source
// pixels [⌊x·w/W⌋, max(⌊x·w/W⌋ + 1, ⌊(x + 1)·w/W⌋)) per axis: a box filter when shrinking, nearest
// neighbour when enlarging, a copy at 1:1.
cv::Mat3b resize_exact(const cv::Mat3b& image, int width_px, int height_px);
// Nearest neighbour (source pixel ⌊x·w/W⌋), for masks and ids.
cv::Mat1b resize_nearest(const cv::Mat1b& image, int width_px, int height_px);

// The radar panel's background: the camera image desaturated (saturation 0.35) and darkened
// (brightness 0.45).
cv::Mat3b darken_desaturate(const cv::Mat3b& image);

// The thermal image shown with a fixed span (thermal_display_grey), white-hot grey or inferno.
cv::Mat3b thermal_to_bgr(const TemperatureImage& thermal, Colormap map, double span_min_c, double span_max_c);

// Person ids as a mask: 255 where an id is set.
cv::Mat1b person_mask(const LabelImage& labels);

// The color of a person id, the same in every panel and strip (Okabe–Ito, cycled).
Rgb8 instance_color(int instance);

}  // namespace radar4d::render
