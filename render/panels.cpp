#include "render/panels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/image_ops.hpp"
#include "render/projection.hpp"
#include "render/text.hpp"

namespace radar4d::render {
namespace {

constexpr Rgb8 kDiscOutline{20, 20, 20};
constexpr Rgb8 kColorbarBacking{16, 16, 16};
constexpr Rgb8 kColorbarText{235, 235, 235};
constexpr Rgb8 kPredictionTint{0, 230, 255};

// Lengths scale with the panel: 1 at 640 px wide.
double panel_scale(cv::Size size) { return size.width / 640.0; }

int box_line_width(cv::Size size) { return std::max(1, static_cast<int>(std::lround(2.0 * panel_scale(size)))); }

std::string number_text(double value, bool sign) {
  char text[32];
  std::snprintf(text, sizeof text, sign ? "%+g" : "%g", value);
  std::string s = text;
  if (s == "+0" || s == "-0") s = "0";
  return s;
}

// Blends `tint` half over `base` (integers).
cv::Vec3b tinted(const cv::Vec3b& base, Rgb8 tint) {
  const cv::Vec3b t = tint.bgr();
  return {static_cast<std::uint8_t>((base[0] + t[0] + 1) / 2), static_cast<std::uint8_t>((base[1] + t[1] + 1) / 2),
          static_cast<std::uint8_t>((base[2] + t[2] + 1) / 2)};
}

cv::Mat3b grey_to_bgr(const cv::Mat1b& mask) {
  cv::Mat3b out(mask.rows, mask.cols);
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      const std::uint8_t m = mask(v, u);
      out(v, u) = cv::Vec3b(m, m, m);
    }
  }
  return out;
}

// The binary mask source (person 255) and, for the ground truth, the ids behind it.
struct MaskLayer {
  cv::Mat1b mask;             // 255 person, 0 background, at its own resolution
  const LabelImage* ids = nullptr;  // ground truth only, same resolution
};

MaskLayer mask_layer(const FrameData& frame, MaskSource source) {
  MaskLayer layer;
  if (source == MaskSource::kGroundTruth) {
    layer.mask = person_mask(frame.labels);
    layer.ids = &frame.labels;
    return layer;
  }
  if (!frame.mask_pred) throw std::invalid_argument("frame " + std::to_string(frame.frame) + " has no mask_pred.png");
  layer.mask = cv::Mat1b(frame.mask_pred->rows, frame.mask_pred->cols);
  for (int v = 0; v < layer.mask.rows; ++v) {
    for (int u = 0; u < layer.mask.cols; ++u) layer.mask(v, u) = (*frame.mask_pred)(v, u) >= 128 ? 255 : 0;
  }
  return layer;
}

}  // namespace

cv::Size panel_size(const FrameData& frame, const PanelOptions& options) {
  if (options.width_px < 0 || options.height_px < 0) {
    throw std::invalid_argument("panel size must not be negative: " + std::to_string(options.width_px) + "x" +
                                std::to_string(options.height_px));
  }
  const PinholeIntrinsics& k = frame.calibration.camera.intrinsics;
  const int width = options.width_px > 0 ? options.width_px : k.width_px;
  int height = options.height_px;
  if (height == 0) {
    height = k.width_px > 0 ? static_cast<int>(std::lround(static_cast<double>(width) * k.height_px / k.width_px)) : 0;
  }
  if (width <= 0 || height <= 0) throw std::invalid_argument("the frame has no camera size to take the panel size from");
  return {width, std::max(1, height)};
}

ColorScale radar_color_scale(const PanelOptions& options) {
  return options.coloring == RadarColoring::kPower ? power_scale(options.power_min_db, options.power_max_db)
                                                   : doppler_scale(options.doppler_max_mps);
}

PanelRenderer::PanelRenderer(const PanelOptions& defaults, int max_panel_px)
    : PanelRenderer(create_offscreen_gl_context(std::max(max_panel_px, defaults.width_px),
                                                std::max(max_panel_px, defaults.height_px)),
                    defaults) {}

PanelRenderer::PanelRenderer(std::unique_ptr<GlContext> context, const PanelOptions& defaults)
    : defaults_(defaults), context_(std::move(context)) {
  if (!context_) throw std::invalid_argument("PanelRenderer needs a GL context");
  canvas_ = std::make_unique<Canvas>(*context_);
}

PanelRenderer::~PanelRenderer() { canvas_.reset(); }

std::string PanelRenderer::gl_description() const { return context_->description(); }

void PanelRenderer::draw_boxes(const FrameData& frame, const FrameCamera& camera, cv::Size size,
                               const PanelOptions& options) {
  if (!options.boxes || frame.people.empty()) return;
  const PinholeIntrinsics k = scaled_intrinsics(camera.intrinsics, size.width, size.height);
  const Eigen::Isometry3d optical_from_world = frame.optical_from_world(camera);
  const int line = box_line_width(size);
  for (const PersonBox& person : frame.people) {
    const auto rect = project_box(person.min_world_m, person.max_world_m, optical_from_world, k);
    if (rect) canvas_->draw_rect_outline(*rect, line, instance_color(person.instance));
  }
}

cv::Mat3b PanelRenderer::camera_panel(const FrameData& frame, const PanelOptions& options) {
  const cv::Size size = panel_size(frame, options);
  const cv::Mat3b image = resize_exact(to_bgr(frame.camera), size.width, size.height);
  canvas_->begin(size.width, size.height);
  canvas_->draw_image(image);
  draw_boxes(frame, frame.calibration.camera, size, options);
  return canvas_->read_bgr();
}

cv::Mat3b PanelRenderer::thermal_panel(const FrameData& frame, const PanelOptions& options) {
  const cv::Size size = panel_size(frame, options);
  const Colormap map = options.thermal_style == ThermalStyle::kInferno ? Colormap::kInferno : Colormap::kWhiteHot;
  const cv::Mat3b image = resize_exact(
      thermal_to_bgr(frame.thermal, map, options.thermal_span_min_c, options.thermal_span_max_c), size.width,
      size.height);
  canvas_->begin(size.width, size.height);
  canvas_->draw_image(image);
  draw_boxes(frame, frame.calibration.thermal, size, options);
  return canvas_->read_bgr();
}

cv::Mat3b PanelRenderer::radar_panel(const FrameData& frame, const PanelOptions& options) {
  const cv::Size size = panel_size(frame, options);
  const ColorScale scale = radar_color_scale(options);
  if (!(options.disc_min_radius_px > 0) || options.disc_max_radius_px < options.disc_min_radius_px) {
    throw std::invalid_argument("disc radii need 0 < min <= max");
  }
  const cv::Mat3b background = darken_desaturate(resize_exact(to_bgr(frame.camera), size.width, size.height));
  canvas_->begin(size.width, size.height);
  canvas_->draw_image(background);

  // Radar points, far first, as discs colored by power or Doppler.
  const PinholeIntrinsics k = scaled_intrinsics(frame.calibration.camera.intrinsics, size.width, size.height);
  const std::vector<ProjectedPoint> projected =
      project_radar_points(frame.radar_points, frame.calibration.camera.optical_from_radar, k);
  std::vector<Disc> discs;
  discs.reserve(projected.size());
  for (const ProjectedPoint& p : projected) {
    const RadarPoint& r = frame.radar_points[p.index];
    const double range = r.range_m > 0 ? r.range_m : std::hypot(r.x_m, r.y_m, r.z_m);
    const double radius =
        std::clamp(options.disc_radius_k_px_m / std::max(range, 1e-3), options.disc_min_radius_px, options.disc_max_radius_px);
    const double value = options.coloring == RadarColoring::kPower ? r.power_db : r.doppler_mps;
    discs.push_back({static_cast<float>(p.u_px), static_cast<float>(p.v_px), static_cast<float>(radius), scale(value),
                     kDiscOutline});
  }
  canvas_->draw_discs(discs);
  draw_boxes(frame, frame.calibration.camera, size, options);
  if (!options.colorbar) return canvas_->read_bgr();

  // The colorbar: a vertical bar at the top right, max at the top, with three labelled ticks.
  const double s = panel_scale(size);
  const int margin = std::max(4, static_cast<int>(std::lround(10 * s)));
  const int bar_w = std::max(6, static_cast<int>(std::lround(12 * s)));
  const int bar_h = std::max(16, static_cast<int>(std::lround(size.height * 0.45)));
  const int tick = std::max(2, static_cast<int>(std::lround(4 * s)));
  const double font = std::max(0.3, 0.42 * s);
  const bool sign = options.coloring == RadarColoring::kDoppler;
  const double mid = 0.5 * (scale.min_value + scale.max_value);
  const std::vector<std::pair<std::string, double>> labels = {
      {number_text(scale.max_value, sign) + " " + scale.unit, 0.0},
      {number_text(mid, sign), 0.5},
      {number_text(scale.min_value, sign), 1.0},
  };
  int label_w = 0;
  for (const auto& [text, at] : labels) label_w = std::max(label_w, text_width_px(text, font));
  const int text_h = text_height_px(font);
  const int bar_x = size.width - margin - bar_w;
  const int bar_y = margin + text_h / 2 + 2;
  const int pad = 3;
  const cv::Rect backing(bar_x - tick - 2 - label_w - pad, bar_y - text_h / 2 - pad,
                         label_w + tick + 2 + bar_w + 2 * pad, bar_h + text_h + 2 * pad);
  std::vector<FilledRect> rects;
  rects.push_back({backing, kColorbarBacking});
  for (int i = 0; i < bar_h; ++i) {
    const double t = 1.0 - static_cast<double>(i) / (bar_h - 1);
    rects.push_back({{bar_x, bar_y + i, bar_w, 1}, map_color(scale.map, t)});
  }
  for (const auto& [text, at] : labels) {
    const int y = bar_y + static_cast<int>(std::lround(at * (bar_h - 1)));
    rects.push_back({{bar_x - tick, y, tick, 1}, kColorbarText});
  }
  canvas_->fill_rects(rects);
  cv::Mat3b panel = canvas_->read_bgr();
  const int cap = cap_height_px(font);
  for (const auto& [text, at] : labels) {
    const int y = bar_y + static_cast<int>(std::lround(at * (bar_h - 1)));
    draw_text(panel, text, bar_x - tick - 2, y + cap / 2, font, kColorbarText, Align::kRight);
  }
  return panel;
}

cv::Mat3b PanelRenderer::mask_panel(const FrameData& frame, const PanelOptions& options, MaskSource source) {
  const cv::Size size = panel_size(frame, options);
  const MaskLayer layer = mask_layer(frame, source);
  if (options.mask_style == MaskStyle::kBinary) {
    const cv::Mat3b image = grey_to_bgr(resize_nearest(layer.mask, size.width, size.height));
    canvas_->begin(size.width, size.height);
    canvas_->draw_image(image);
    draw_boxes(frame, frame.calibration.thermal, size, options);
    return canvas_->read_bgr();
  }

  // Overlay on the color camera: each panel pixel's ray turned into the thermal camera (the
  // rotation between the cameras, no translation) and looked up in the mask, nearest.
  cv::Mat3b image = resize_exact(to_bgr(frame.camera), size.width, size.height);
  const PinholeIntrinsics kc = scaled_intrinsics(frame.calibration.camera.intrinsics, size.width, size.height);
  const PinholeIntrinsics kt = scaled_intrinsics(frame.calibration.thermal.intrinsics, layer.mask.cols, layer.mask.rows);
  const Eigen::Matrix3d thermal_from_camera =
      (frame.calibration.thermal.body_from_optical.inverse() * frame.calibration.camera.body_from_optical).linear();
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const Eigen::Vector3d ray((u - kc.cx_px) / kc.fx_px, (v - kc.cy_px) / kc.fy_px, 1.0);
      const Eigen::Vector3d d = thermal_from_camera * ray;
      if (!(d.z() > 1e-9)) continue;
      const long ut = std::lround(kt.fx_px * d.x() / d.z() + kt.cx_px);
      const long vt = std::lround(kt.fy_px * d.y() / d.z() + kt.cy_px);
      if (ut < 0 || vt < 0 || ut >= layer.mask.cols || vt >= layer.mask.rows) continue;
      if (layer.mask(static_cast<int>(vt), static_cast<int>(ut)) == 0) continue;
      const Rgb8 tint = layer.ids ? instance_color(layer.ids->at(static_cast<int>(ut), static_cast<int>(vt)))
                                  : kPredictionTint;
      image(v, u) = tinted(image(v, u), tint);
    }
  }
  canvas_->begin(size.width, size.height);
  canvas_->draw_image(image);
  draw_boxes(frame, frame.calibration.camera, size, options);
  return canvas_->read_bgr();
}

}  // namespace radar4d::render
