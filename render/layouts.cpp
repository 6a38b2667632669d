#include "render/layouts.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "render/text.hpp"

namespace radar4d::render {
namespace {

constexpr Rgb8 kPaper{255, 255, 255};
constexpr Rgb8 kInk{30, 30, 30};
constexpr Rgb8 kMuted{100, 100, 100};

double scale_of(cv::Size panel) { return panel.width / 640.0; }

int scaled(double value, double s, int at_least) { return std::max(at_least, static_cast<int>(std::lround(value * s))); }

std::string tag_words(const std::string& key, const std::string& value) {
  static const std::map<std::string, std::string> kWords = {
      {"carwash", "Car wash"}, {"car_wash", "Car wash"}, {"tent", "Tent"}, {"ego-motion", "Ego-motion"},
      {"stationary", "Stationary"}};
  (void)key;
  const auto it = kWords.find(value);
  if (it != kWords.end()) return it->second;
  std::string words = value;
  std::replace(words.begin(), words.end(), '_', ' ');
  if (!words.empty()) words[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(words[0])));
  return words;
}

std::string frame_subtitle(const FrameData& frame) {
  std::string s = frame.scene.empty() ? std::string() : frame.scene + ", ";
  return s + "frame " + std::to_string(frame.frame);
}

PanelOptions uniform_panel(const FrameData& first, const PanelOptions& panel) {
  const cv::Size size = panel_size(first, panel);
  PanelOptions out = panel;
  out.width_px = size.width;
  out.height_px = size.height;
  return out;
}

cv::Mat3b blank(int width, int height) { return cv::Mat3b(height, width, kPaper.bgr()); }

void paste(cv::Mat3b& canvas, const cv::Mat3b& image, int x, int y) { image.copyTo(canvas(cv::Rect(x, y, image.cols, image.rows))); }

// A title centred in a band `height` pixels tall.
void centred_title(cv::Mat3b& canvas, const std::string& text, int x, int y, int width, int height, double font,
                   Rgb8 color) {
  const double fitted = fit_text_scale(text, width - 4, font);
  const int cap = cap_height_px(fitted);
  draw_text(canvas, text, x + width / 2, y + (height + cap) / 2, fitted, color, Align::kCentre);
}

// A row label drawn along a band `length` long and `thickness` wide, reading upwards.
cv::Mat3b vertical_label(const std::string& text, int length, int thickness, double font) {
  cv::Mat3b band = blank(length, thickness);
  centred_title(band, text, 0, 0, length, thickness, font, kInk);
  cv::Mat3b out;
  cv::rotate(band, out, cv::ROTATE_90_COUNTERCLOCKWISE);
  return out;
}

std::string radar_title(const PanelOptions& panel) {
  return panel.coloring == RadarColoring::kPower ? "radar: power (dB)" : "radar: Doppler (m/s)";
}

// A small tag in a panel's corner ("ground truth" in a prediction row).
void corner_tag(cv::Mat3b& panel, const std::string& text) {
  const double s = scale_of(panel.size());
  const double font = std::max(0.3, 0.4 * s);
  const int cap = cap_height_px(font);
  const int pad = scaled(4, s, 2);
  const int w = text_width_px(text, font) + 2 * pad;
  const cv::Rect r(pad, pad, std::min(w, panel.cols - pad), std::min(cap + 2 * pad, panel.rows - pad));
  panel(r).setTo(cv::Vec3b(60, 60, 60));
  draw_text(panel, text, r.x + pad, r.y + pad + cap, font, {230, 230, 230});
}

}  // namespace

std::string scenario_caption(const FrameData& frame) {
  std::vector<std::string> parts;
  for (const char* key : {"environment", "motion", "visibility"}) {
    const auto it = frame.scene_tags.find(key);
    if (it != frame.scene_tags.end() && !it->second.empty()) parts.push_back(tag_words(key, it->second));
  }
  if (parts.empty()) return frame.scene.empty() ? "frame " + std::to_string(frame.frame) : frame.scene;
  std::string caption;
  for (const auto& p : parts) caption += (caption.empty() ? "" : " - ") + p;
  return caption;
}

cv::Mat3b figure1_strip(PanelRenderer& renderer, const FrameData& frame, const LayoutOptions& options) {
  const PanelOptions panel = uniform_panel(frame, options.panel.value_or(renderer.options()));
  const cv::Size size(panel.width_px, panel.height_px);
  const bool predicted = frame.mask_pred.has_value();
  const std::vector<std::pair<std::string, cv::Mat3b>> panels = {
      {"camera", renderer.camera_panel(frame, panel)},
      {"thermal", renderer.thermal_panel(frame, panel)},
      {radar_title(panel), renderer.radar_panel(frame, panel)},
      {predicted ? "prediction" : "ground truth",
       renderer.mask_panel(frame, panel, predicted ? MaskSource::kPrediction : MaskSource::kGroundTruth)},
  };
  const double s = scale_of(size);
  const int gap = std::max(0, options.gap_px);
  const int title_h = options.captions ? scaled(24, s, 14) : 0;
  const double font = std::max(0.35, 0.55 * s);
  const int columns = options.arrangement == Figure1Arrangement::kRow ? 4 : 2;
  const int rows = 4 / columns;
  cv::Mat3b strip = blank(columns * size.width + (columns + 1) * gap, rows * (title_h + size.height) + (rows + 1) * gap);
  for (int i = 0; i < 4; ++i) {
    const int x = gap + (i % columns) * (size.width + gap);
    const int y = gap + (i / columns) * (title_h + size.height + gap);
    if (options.captions) centred_title(strip, panels[static_cast<std::size_t>(i)].first, x, y, size.width, title_h, font, kInk);
    paste(strip, panels[static_cast<std::size_t>(i)].second, x, y + title_h);
  }
  return strip;
}

cv::Mat3b grid_strip(PanelRenderer& renderer, const std::vector<FrameData>& frames, const LayoutOptions& options) {
  if (frames.empty()) throw std::invalid_argument("a grid strip needs at least one frame");
  const PanelOptions panel = uniform_panel(frames.front(), options.panel.value_or(renderer.options()));
  const cv::Size size(panel.width_px, panel.height_px);
  const bool any_prediction =
      std::any_of(frames.begin(), frames.end(), [](const FrameData& f) { return f.mask_pred.has_value(); });

  enum class Row { kCamera, kThermal, kPrediction, kRadar, kGroundTruth };
  std::vector<std::pair<Row, std::string>> rows = {
      {Row::kCamera, "camera"}, {Row::kThermal, "thermal"},
      {Row::kPrediction, any_prediction ? "prediction" : "ground truth"}};
  if (options.radar_row) rows.push_back({Row::kRadar, panel.coloring == RadarColoring::kPower ? "radar (dB)" : "radar (m/s)"});
  // Without any prediction the prediction row already is the ground truth.
  if (options.ground_truth_row && any_prediction) rows.push_back({Row::kGroundTruth, "ground truth"});

  const double s = scale_of(size);
  const int gap = std::max(0, options.gap_px);
  const int label_w = options.captions ? scaled(26, s, 16) : 0;
  const int title_h = options.captions ? scaled(24, s, 14) : 0;
  const int subtitle_h = options.captions ? scaled(18, s, 12) : 0;
  const double title_font = std::max(0.35, 0.55 * s);
  const double subtitle_font = std::max(0.3, 0.42 * s);
  const int n_cols = static_cast<int>(frames.size()), n_rows = static_cast<int>(rows.size());
  const int header_h = title_h + subtitle_h;
  cv::Mat3b strip = blank(label_w + n_cols * size.width + (n_cols + 1) * gap,
                          header_h + n_rows * size.height + (n_rows + 1) * gap);

  for (int c = 0; c < n_cols; ++c) {
    const FrameData& frame = frames[static_cast<std::size_t>(c)];
    const int x = label_w + gap + c * (size.width + gap);
    if (options.captions) {
      centred_title(strip, scenario_caption(frame), x, 0, size.width, title_h, title_font, kInk);
      centred_title(strip, frame_subtitle(frame), x, title_h, size.width, subtitle_h, subtitle_font, kMuted);
    }
    for (int r = 0; r < n_rows; ++r) {
      const int y = header_h + gap + r * (size.height + gap);
      cv::Mat3b image;
      switch (rows[static_cast<std::size_t>(r)].first) {
        case Row::kCamera: image = renderer.camera_panel(frame, panel); break;
        case Row::kThermal: image = renderer.thermal_panel(frame, panel); break;
        case Row::kRadar: image = renderer.radar_panel(frame, panel); break;
        case Row::kGroundTruth: image = renderer.mask_panel(frame, panel, MaskSource::kGroundTruth); break;
        case Row::kPrediction:
          if (frame.mask_pred) {
            image = renderer.mask_panel(frame, panel, MaskSource::kPrediction);
          } else {
            image = renderer.mask_panel(frame, panel, MaskSource::kGroundTruth);
            if (any_prediction && options.captions) corner_tag(image, "ground truth");
          }
          break;
      }
      paste(strip, image, x, y);
    }
  }
  if (options.captions) {
    for (int r = 0; r < n_rows; ++r) {
      const int y = header_h + gap + r * (size.height + gap);
      paste(strip, vertical_label(rows[static_cast<std::size_t>(r)].second, size.height, label_w, title_font), 0, y);
    }
  }
  return strip;
}

void write_strip_png(const std::filesystem::path& file, const cv::Mat3b& strip) {
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", strip, png, {cv::IMWRITE_PNG_COMPRESSION, 6})) throw std::runtime_error("cannot encode the PNG");
  const std::filesystem::path folder = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder)) {
    throw InputError(folder.string(), 0, "cannot create the output folder" + (ec ? ": " + ec.message() : std::string()));
  }
  try {
    write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  } catch (const std::runtime_error&) {
    throw InputError(file.string(), 0, "cannot write the output file (is its folder writable?)");
  }
}

}  // namespace radar4d::render
