// Uses an installed radar4d (find_package(radar4d)): simulates the first frame of the installed
// scenes/yard_demo.yaml (radar4d::sim), projects its points into the thermal image and the five
// heatmap views (radar4d::infer) and draws the radar panel off-screen (radar4d::render).
//   radar4d_consumer [PANEL_PNG]
#include <opencv2/core.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <numeric>
#include <optional>
#include <vector>

#include "infer/heatmap/heatmaps.hpp"
#include "render/frame_folder.hpp"
#include "render/layouts.hpp"
#include "render/panels.hpp"
#include "sim/scene/scene_loader.hpp"
#include "sim/simulator.hpp"

namespace fs = std::filesystem;
using namespace radar4d;

int main(int argc, char** argv) {
  try {
    const fs::path data = RADAR4D_CONSUMER_DATA_DIR;
    sim::SceneLoadOptions load;
    load.assets_dir = data / "assets";  // the scene's assets/... meshes, from the installation
    const sim::Scene scene = sim::load_scene((data / "scenes" / "yard_demo.yaml").string(), load);
    sim::Simulator simulator(scene);
    const sim::SimulatedFrame frame = simulator.simulate(0);
    const SensorCalibration& calibration = simulator.calibration();

    const PinholeIntrinsics& thermal = calibration.thermal.intrinsics;
    const std::vector<infer::ProjectedPoint> in_image =
        infer::project_to_image(frame.radar.points, calibration.thermal_from_radar(), thermal);
    infer::PointStatisticsAccumulator accumulator;
    accumulator.add(in_image);
    const std::optional<infer::PointStatistics> stats = accumulator.result();
    if (!stats) {
      std::fprintf(stderr, "consumer: no radar point in the thermal image\n");
      return 1;
    }
    const infer::HeatmapSet views = infer::project_heatmaps(in_image, *stats, infer::Realization::kMaxPower,
                                                            infer::ImageSize{thermal.width_px, thermal.height_px});
    const std::vector<double>& ea = views[infer::View::kElevationAzimuth].values;
    const double ea_sum = std::accumulate(ea.begin(), ea.end(), 0.0);

    render::FrameData panel_frame;
    panel_frame.scene = scene.name;
    panel_frame.camera = simulator.camera_image(frame);
    panel_frame.radar_points = frame.radar.points;
    panel_frame.world_from_body = frame.ego.world_from_body;
    panel_frame.calibration.body_from_radar = calibration.body_from_radar;
    panel_frame.calibration.camera = {calibration.camera.intrinsics, calibration.camera.body_from_optical(),
                                      calibration.camera_from_radar()};
    panel_frame.calibration.thermal = {thermal, calibration.thermal.body_from_optical(), calibration.thermal_from_radar()};
    render::PanelOptions options;
    options.width_px = 320;
    render::PanelRenderer renderer(options, 512);
    const cv::Mat3b panel = renderer.radar_panel(panel_frame);
    if (argc > 1) render::write_strip_png(argv[1], panel);

    std::printf("consumer: %zu points, %zu projected into the thermal image, EA sum %.6g, radar panel %dx%d (%s)\n",
                frame.radar.points.size(), in_image.size(), ea_sum, panel.cols, panel.rows,
                renderer.gl_description().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
