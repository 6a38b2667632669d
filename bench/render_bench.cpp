// radar4d_render_bench: how long a figure strip takes, panel by panel, once the PanelRenderer
// exists (the GL context and shaders are made once per process and reused).
//
//   radar4d_render_bench [DIR [FRAME]] [--repeats N] [--points N]
//
// With DIR (a `radar4d simulate` output folder) it renders that frame; without, a synthetic
// 640×512 frame with --points radar points (default 2000; the build notes' figure is 100k on
// 512×512). Reported: the median over repeats of read_frame, each panel, figure1 (row) and a
// 4-column grid; and, as the peer, the same radar panel drawn on the CPU with OpenCV
// (cv::circle filled + outline), so the GL path can be compared with the obvious alternative.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "core/random.hpp"
#include "render/colormap.hpp"
#include "render/frame_folder.hpp"
#include "render/image_ops.hpp"
#include "render/layouts.hpp"
#include "render/panels.hpp"
#include "render/projection.hpp"

namespace {

using namespace radar4d;
using namespace radar4d::render;

double median_ms(int repeats, const std::function<void()>& work) {
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    work();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

// Uniform in [0, 1) from (stream, index): the synthetic frame is the same on every run.
double unit(int stream, int index) {
  return static_cast<double>(mix64(static_cast<std::uint64_t>(index) * 8 + static_cast<std::uint64_t>(stream)) >> 11) *
         0x1.0p-53;
}

// A 640×512 frame: a textured camera image, a warm person in the thermal image and labels,
// radar points in front of the camera spread over 2–40 m.
FrameData synthetic_frame(int points) {
  FrameData f;
  const int w = 640, h = 512;
  f.camera = Rgb8Image(w, h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      f.camera.set(u, v, {static_cast<std::uint8_t>(u * 255 / w), static_cast<std::uint8_t>(v * 255 / h),
                          static_cast<std::uint8_t>((u ^ v) & 255)});
    }
  }
  f.thermal = TemperatureImage(w, h, 288.15f);
  f.labels = LabelImage(w, h);
  for (int v = 200; v < 400; ++v) {
    for (int u = 300; u < 360; ++u) {
      f.thermal.at(u, v) = 306.0f;
      f.labels.at(u, v) = 1;
    }
  }
  const PinholeIntrinsics k = PinholeIntrinsics::from_hfov(w, h, 60.0 * 3.14159265358979 / 180.0);
  f.calibration.camera.intrinsics = k;
  f.calibration.thermal.intrinsics = k;
  Eigen::Isometry3d body_from_optical = Eigen::Isometry3d::Identity();
  body_from_optical.linear() = optical_from_body_axes().transpose();
  f.calibration.camera.body_from_optical = body_from_optical;
  f.calibration.thermal.body_from_optical = body_from_optical;
  f.calibration.camera.optical_from_radar = body_from_optical.inverse();
  f.calibration.thermal.optical_from_radar = body_from_optical.inverse();
  for (int i = 0; i < points; ++i) {
    const double r = 2.0 + 38.0 * unit(1, i);
    const double az = (unit(2, i) - 0.5) * 0.9;
    const double el = (unit(3, i) - 0.5) * 0.6;
    RadarPoint p;
    p.x_m = static_cast<float>(r * std::cos(el) * std::cos(az));
    p.y_m = static_cast<float>(r * std::cos(el) * std::sin(az));
    p.z_m = static_cast<float>(r * std::sin(el));
    p.range_m = static_cast<float>(r);
    p.power_db = static_cast<float>(10 + 50 * unit(4, i));
    p.doppler_mps = static_cast<float>(6 * unit(5, i) - 3);
    f.radar_points.push_back(p);
  }
  PersonBox person;
  person.instance = 1;
  person.min_world_m = {8.0, -0.6, -1.5};
  person.max_world_m = {8.6, 0.0, 0.3};
  f.people.push_back(person);
  f.scene = "synthetic";
  return f;
}

// The peer: the radar panel drawn with OpenCV on the CPU.
cv::Mat3b opencv_radar_panel(const FrameData& f) {
  const PinholeIntrinsics k = f.calibration.camera.intrinsics;
  cv::Mat3b panel = darken_desaturate(to_bgr(f.camera));
  const ColorScale scale = power_scale();
  for (const ProjectedPoint& p : project_radar_points(f.radar_points, f.calibration.camera.optical_from_radar, k)) {
    const RadarPoint& r = f.radar_points[p.index];
    const int radius = static_cast<int>(std::clamp(40.0 / r.range_m, 2.0, 6.0));
    const cv::Point c(static_cast<int>(std::lround(p.u_px)), static_cast<int>(std::lround(p.v_px)));
    cv::circle(panel, c, radius, scale(r.power_db).scalar(), cv::FILLED, cv::LINE_8);
    cv::circle(panel, c, radius, cv::Scalar(20, 20, 20), 1, cv::LINE_8);
  }
  return panel;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string dir;
    int frame = 0, repeats = 15, points = 2000;
    std::vector<std::string> positional;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
      else if (a == "--points" && i + 1 < argc) points = std::max(0, std::atoi(argv[++i]));
      else if (a == "--help" || a == "-h") {
        std::printf("usage: radar4d_render_bench [DIR [FRAME]] [--repeats N] [--points N]\n");
        return 0;
      } else positional.push_back(a);
    }
    if (!positional.empty()) dir = positional[0];
    if (positional.size() > 1) frame = std::atoi(positional[1].c_str());

    const auto t0 = std::chrono::steady_clock::now();
    PanelRenderer renderer;
    const double setup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    FrameData f;
    double read_ms = 0;
    if (!dir.empty()) {
      read_ms = median_ms(std::max(1, repeats / 3), [&] { f = read_frame(dir, frame); });
    } else {
      f = synthetic_frame(points);
    }
    std::printf("OpenGL: %s\n", renderer.gl_description().c_str());
    std::printf("frame: %s, camera %dx%d, %zu radar points, %zu people\n", dir.empty() ? "synthetic" : dir.c_str(),
                f.camera.width_px, f.camera.height_px, f.radar_points.size(), f.people.size());
    std::printf("context + shaders: %.1f ms (once per process)\n", setup_ms);
    if (!dir.empty()) std::printf("read_frame: %.1f ms\n", read_ms);
    // Warm up: llvmpipe compiles each shader variant on its first draw.
    LayoutOptions layout;
    (void)figure1_strip(renderer, f, layout);

    const PanelOptions panel;
    std::printf("median of %d, panels %dx%d:\n", repeats, f.camera.width_px, f.camera.height_px);
    std::printf("  camera panel   %7.1f ms\n", median_ms(repeats, [&] { (void)renderer.camera_panel(f, panel); }));
    std::printf("  thermal panel  %7.1f ms\n", median_ms(repeats, [&] { (void)renderer.thermal_panel(f, panel); }));
    std::printf("  radar panel    %7.1f ms   (peer, OpenCV on the CPU: %.1f ms)\n",
                median_ms(repeats, [&] { (void)renderer.radar_panel(f, panel); }),
                median_ms(repeats, [&] { (void)opencv_radar_panel(f); }));
    std::printf("  mask panel     %7.1f ms\n",
                median_ms(repeats, [&] { (void)renderer.mask_panel(f, panel, MaskSource::kGroundTruth); }));
    std::printf("  figure1 strip  %7.1f ms   (target <= 150 ms)\n",
                median_ms(repeats, [&] { (void)figure1_strip(renderer, f, layout); }));
    const std::vector<FrameData> columns(4, f);
    std::printf("  grid 4x3       %7.1f ms\n", median_ms(std::max(1, repeats / 3), [&] { (void)grid_strip(renderer, columns, layout); }));
    PanelOptions half;
    half.width_px = 320;
    half.height_px = 256;
    LayoutOptions half_layout;
    half_layout.panel = half;
    std::printf("  figure1 320x256 %6.1f ms\n", median_ms(repeats, [&] { (void)figure1_strip(renderer, f, half_layout); }));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radar4d_render_bench: %s\n", e.what());
    return 2;
  }
}
