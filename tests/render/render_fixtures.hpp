// Small, exactly known frames for the render tests: built in memory, and written as a
// `radar4d simulate` output folder (camera.png, thermal.png, labels.png, radar.pcd, frame.json)
// through the product's writers.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include "core/frame_naming.hpp"
#include "core/atomic_file.hpp"
#include "infer/io/image_png.hpp"
#include "infer/io/label_png.hpp"
#include "infer/io/radar_pcd.hpp"
#include "render/frame_folder.hpp"

namespace radar4d::testing {

inline Eigen::Isometry3d body_from_optical_at(const Eigen::Vector3d& position_m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = optical_from_body_axes().transpose();
  t.translation() = position_m;
  return t;
}

// A 64×48 color camera (60° hfov) and a 40×32 thermal camera (45°), both at the body origin
// looking along +x, as is the radar; the ego at the world origin. One person (id 1) 10 m ahead:
// a 36 °C block in the thermal image and labels, a world box around it, and radar points on it.
inline render::FrameData small_frame() {
  render::FrameData f;
  f.frame = 0;
  f.scene = "fixture";
  f.scene_tags = {{"environment", "mine"}, {"motion", "ego-motion"}, {"visibility", "clear"}};
  const double deg = std::numbers::pi / 180.0;
  f.calibration.camera.intrinsics = PinholeIntrinsics::from_hfov(64, 48, 60 * deg);
  f.calibration.thermal.intrinsics = PinholeIntrinsics::from_hfov(40, 32, 45 * deg);
  for (render::FrameCamera* c : {&f.calibration.camera, &f.calibration.thermal}) {
    c->body_from_optical = body_from_optical_at(Eigen::Vector3d::Zero());
    c->optical_from_radar = c->body_from_optical.inverse();  // radar at the body origin
  }
  f.camera = Rgb8Image(64, 48);
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      f.camera.set(u, v, {static_cast<std::uint8_t>(4 * u), static_cast<std::uint8_t>(5 * v),
                          static_cast<std::uint8_t>((u * 7 + v * 3) % 256)});
    }
  }
  f.thermal = TemperatureImage(40, 32, 288.15f);  // 15 °C
  f.labels = LabelImage(40, 32);
  for (int v = 12; v < 24; ++v) {
    for (int u = 18; u < 22; ++u) {
      f.thermal.at(u, v) = 309.15f;  // 36 °C
      f.labels.at(u, v) = 1;
    }
  }
  render::PersonBox person;
  person.instance = 1;
  person.kind = "person";
  person.action = "stand";
  person.min_world_m = {9.8, -0.3, -0.9};
  person.max_world_m = {10.2, 0.3, 0.9};
  f.people.push_back(person);
  auto point = [](double x, double y, double z, float power_db, float doppler_mps) {
    RadarPoint p;
    p.x_m = static_cast<float>(x);
    p.y_m = static_cast<float>(y);
    p.z_m = static_cast<float>(z);
    p.range_m = static_cast<float>(std::sqrt(x * x + y * y + z * z));
    p.azimuth_rad = static_cast<float>(std::atan2(y, x));
    p.elevation_rad = static_cast<float>(std::atan2(z, std::hypot(x, y)));
    p.power_db = power_db;
    p.doppler_mps = doppler_mps;
    p.label = 1;
    p.instance = 1;
    return p;
  };
  f.radar_points = {point(10, 0, 0, 35, 0), point(10, 0.2, 0.5, 60, -3), point(5, -1, 0, 10, 3),
                    point(-4, 0, 0, 40, 0) /* behind the cameras */};
  return f;
}

inline nlohmann::ordered_json matrix_json(const Eigen::Isometry3d& t) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  const Eigen::Matrix4d m = t.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return {{"matrix", rows}};
}

inline nlohmann::ordered_json camera_json(const render::FrameCamera& c) {
  const PinholeIntrinsics& k = c.intrinsics;
  return {{"intrinsics",
           {{"width_px", k.width_px}, {"height_px", k.height_px}, {"fx_px", k.fx_px}, {"fy_px", k.fy_px},
            {"cx_px", k.cx_px}, {"cy_px", k.cy_px}}},
          {"body_from_optical", matrix_json(c.body_from_optical)},
          {"optical_from_radar", matrix_json(c.optical_from_radar)}};
}

inline nlohmann::ordered_json frame_json_of(const render::FrameData& f, bool with_tags = true) {
  nlohmann::ordered_json j;
  j["frame"] = f.frame;
  j["time_s"] = f.time_s;
  j["scene"] = f.scene;
  j["ego"] = {{"world_from_body", matrix_json(f.world_from_body)}};
  j["calibration"] = {{"body_from_radar", matrix_json(f.calibration.body_from_radar)},
                      {"thermal", camera_json(f.calibration.thermal)},
                      {"camera", camera_json(f.calibration.camera)}};
  nlohmann::ordered_json people = nlohmann::ordered_json::array();
  for (const auto& p : f.people) {
    people.push_back({{"instance", p.instance},
                      {"kind", p.kind},
                      {"action", p.action},
                      {"box_world_m",
                       {{"min", {p.min_world_m.x(), p.min_world_m.y(), p.min_world_m.z()}},
                        {"max", {p.max_world_m.x(), p.max_world_m.y(), p.max_world_m.z()}}}}});
  }
  j["people"] = people;
  if (with_tags) {
    nlohmann::ordered_json tags = nlohmann::ordered_json::object();
    for (const auto& [k, v] : f.scene_tags) tags[k] = v;
    j["scene_tags"] = tags;
  }
  return j;
}

inline std::filesystem::path frame_dir(const std::filesystem::path& run, int frame) {
  return run / "frames" / frame_folder_name(frame);
}

// Writes `f` as frame `frame` of the output folder `run`.
inline void write_frame_folder(const std::filesystem::path& run, const render::FrameData& f, int frame,
                               bool with_tags = true) {
  const std::filesystem::path dir = frame_dir(run, frame);
  std::filesystem::create_directories(dir);
  infer::write_rgb8_png(dir / "camera.png", f.camera);
  infer::write_temperature_png(dir / "thermal.png", f.thermal);
  infer::write_label_png(dir / "labels.png", f.labels);
  infer::write_radar_pcd(dir / "radar.pcd", f.radar_points);
  render::FrameData numbered = f;
  numbered.frame = frame;
  write_file_atomically(dir / "frame.json", frame_json_of(numbered, with_tags).dump(2));
}

}  // namespace radar4d::testing
