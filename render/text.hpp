// Captions and labels in OpenCV's Hershey fonts: vector fonts built into OpenCV, so the same
// text gives the same pixels on every machine (no system fonts). Hershey has ASCII glyphs only:
// ascii_text() spells dashes and other non-ASCII characters in ASCII first.
#pragma once

#include <opencv2/core.hpp>

#include <string>

#include "render/color.hpp"

namespace radar4d::render {

inline constexpr int kFont = 0;  // cv::FONT_HERSHEY_SIMPLEX

// "Mine — Ego-motion" → "Mine - Ego-motion"; "0–9" → "0-9"; "×" → "x"; other non-ASCII → "?".
std::string ascii_text(const std::string& text);

// Height (cap height plus descender) in pixels of text at `scale`.
int text_height_px(double scale, int thickness = 1);
// Height of a digit or capital above the baseline.
int cap_height_px(double scale, int thickness = 1);
int text_width_px(const std::string& text, double scale, int thickness = 1);

// The largest scale ≤ preferred at which `text` fits in max_width_px (at least min_scale).
double fit_text_scale(const std::string& text, int max_width_px, double preferred, double min_scale = 0.25,
                      int thickness = 1);

enum class Align { kLeft, kCentre, kRight };
// Draws `text` with its baseline at y, aligned on x.
void draw_text(cv::Mat3b& image, const std::string& text, int x, int baseline_y, double scale, Rgb8 color,
               Align align = Align::kLeft, int thickness = 1);

}  // namespace radar4d::render
