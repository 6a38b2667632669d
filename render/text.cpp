#include "render/text.hpp"

#include <opencv2/imgproc.hpp>

namespace radar4d::render {

std::string ascii_text(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    // One UTF-8 sequence.
    std::size_t n = (c >= 0xF0) ? 4 : (c >= 0xE0) ? 3 : (c >= 0xC0) ? 2 : 1;
    n = std::min(n, text.size() - i);
    const std::string seq = text.substr(i, n);
    if (seq == "\u2014") out += " - ";        // em dash
    else if (seq == "\u2013") out += "-";     // en dash
    else if (seq == "\u2212") out += "-";     // minus
    else if (seq == "\u00d7") out += "x";     // multiplication sign
    else if (seq == "\u00b0") out += " deg";  // degree
    else if (seq == "\u00b1") out += "+/-";
    else out += "?";
    i += n;
  }
  // " - " next to existing spaces: "a  -  b" → "a - b".
  std::string tidy;
  for (char c : out) {
    if (c == ' ' && !tidy.empty() && tidy.back() == ' ') continue;
    tidy += c;
  }
  return tidy;
}

int text_height_px(double scale, int thickness) {
  int baseline = 0;
  const cv::Size s = cv::getTextSize("Ag", kFont, scale, thickness, &baseline);
  return s.height + baseline;
}

int cap_height_px(double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize("0", kFont, scale, thickness, &baseline).height;
}

int text_width_px(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(ascii_text(text), kFont, scale, thickness, &baseline).width;
}

double fit_text_scale(const std::string& text, int max_width_px, double preferred, double min_scale, int thickness) {
  double scale = preferred;
  while (scale > min_scale && text_width_px(text, scale, thickness) > max_width_px) scale -= 0.025;
  return std::max(scale, min_scale);
}

void draw_text(cv::Mat3b& image, const std::string& text, int x, int baseline_y, double scale, Rgb8 color, Align align,
               int thickness) {
  const std::string ascii = ascii_text(text);
  const int width = text_width_px(ascii, scale, thickness);
  const int left = align == Align::kLeft ? x : align == Align::kCentre ? x - width / 2 : x - width;
  cv::putText(image, ascii, cv::Point(left, baseline_y), kFont, scale, color.scalar(), thickness, cv::LINE_AA);
}

}  // namespace radar4d::render
