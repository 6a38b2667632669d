// The figure panels (rendering-and-golden.md): camera, thermal, radar and masks, each a
// width × height OpenCV B, G, R image drawn off-screen with OpenGL. A PanelRenderer owns the
// GL context and the canvas: create it once and reuse it for every panel and strip.
//
// Fixed ranges everywhere (power dB, Doppler m/s, thermal °C): nothing is normalised per frame.
// Person boxes come from the ground truth (frame.json's world boxes), projected into the
// panel's camera: the thermal camera for thermal and mask panels, the color camera for camera
// and radar panels; each person id has one color (instance_color) in every panel.
#pragma once

#include <opencv2/core.hpp>

#include <memory>
#include <string>

#include "render/colormap.hpp"
#include "render/frame_folder.hpp"
#include "render/gl/canvas.hpp"
#include "render/gl/gl_context.hpp"

namespace radar4d::render {

enum class RadarColoring { kPower, kDoppler };
enum class ThermalStyle { kWhiteHot, kInferno };
enum class MaskSource { kGroundTruth, kPrediction };
// kBinary: person white on black in the thermal camera's frame, as in the paper. kOverlay: the
// mask tinted over the color camera image (mapped through the cameras' rotation, i.e. at
// infinite depth; the few-cm baseline's parallax remains).
enum class MaskStyle { kBinary, kOverlay };

struct PanelOptions {
  // The panel's size; 0 takes the color camera's width, and a height of 0 keeps its aspect.
  // Images are scaled to it (box filter when shrinking), intrinsics with them.
  int width_px = 0;
  int height_px = 0;

  RadarColoring coloring = RadarColoring::kPower;
  double power_min_db = kPowerMinDb;
  double power_max_db = kPowerMaxDb;
  double doppler_max_mps = kDopplerMaxMps;
  // Disc radius clamp(k / range, min, max) px.
  double disc_radius_k_px_m = 40.0;
  double disc_min_radius_px = 2.0;
  double disc_max_radius_px = 6.0;
  bool colorbar = true;

  ThermalStyle thermal_style = ThermalStyle::kWhiteHot;
  double thermal_span_min_c = 10.0;
  double thermal_span_max_c = 40.0;

  MaskStyle mask_style = MaskStyle::kBinary;
  bool boxes = true;
};

// The panel size `options` gives for this frame (see PanelOptions::width_px).
cv::Size panel_size(const FrameData& frame, const PanelOptions& options);

// The radar panel's color scale for these options.
ColorScale radar_color_scale(const PanelOptions& options);

class PanelRenderer {
 public:
  // Creates the off-screen GL context (panels up to max_panel_px, or the defaults' size when
  // larger, on each side) and the canvas. `defaults` are the options of the one-argument panel
  // calls and of layouts whose LayoutOptions::panel is unset.
  explicit PanelRenderer(const PanelOptions& defaults = {}, int max_panel_px = 2048);
  // On a given context (e.g. an EGL one).
  explicit PanelRenderer(std::unique_ptr<GlContext> context, const PanelOptions& defaults = {});
  ~PanelRenderer();
  PanelRenderer(const PanelRenderer&) = delete;
  PanelRenderer& operator=(const PanelRenderer&) = delete;

  const PanelOptions& options() const { return defaults_; }
  // "GL_RENDERER / GL_VERSION" of the context, for fingerprints.
  std::string gl_description() const;
  Canvas& canvas() { return *canvas_; }

  cv::Mat3b camera_panel(const FrameData& frame, const PanelOptions& options);
  cv::Mat3b thermal_panel(const FrameData& frame, const PanelOptions& options);
  cv::Mat3b radar_panel(const FrameData& frame, const PanelOptions& options);
  // kPrediction needs frame.mask_pred (std::invalid_argument otherwise).
  cv::Mat3b mask_panel(const FrameData& frame, const PanelOptions& options, MaskSource source);

  // The same with options().
  cv::Mat3b camera_panel(const FrameData& frame) { return camera_panel(frame, defaults_); }
  cv::Mat3b thermal_panel(const FrameData& frame) { return thermal_panel(frame, defaults_); }
  cv::Mat3b radar_panel(const FrameData& frame) { return radar_panel(frame, defaults_); }
  cv::Mat3b mask_panel(const FrameData& frame, MaskSource source) { return mask_panel(frame, defaults_, source); }

 private:
  void draw_boxes(const FrameData& frame, const FrameCamera& camera, cv::Size size, const PanelOptions& options);

  PanelOptions defaults_;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<Canvas> canvas_;
};

}  // namespace radar4d::render
