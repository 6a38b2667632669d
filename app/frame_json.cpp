#include "app/frame_json.hpp"

#include <utility>

#include "core/rotation.hpp"

namespace radar4d::app {
namespace {

using nlohmann::ordered_json;

// Adding 0.0 turns −0.0 into 0.0, so the files do not show signed zeros.
double tidy(double value) { return value + 0.0; }

ordered_json vec(const Eigen::Vector3d& v) { return ordered_json::array({tidy(v.x()), tidy(v.y()), tidy(v.z())}); }

// Row-major 4×4.
ordered_json matrix(const Eigen::Isometry3d& t) {
  ordered_json rows = ordered_json::array();
  const Eigen::Matrix4d m = t.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back(ordered_json::array({tidy(m(r, 0)), tidy(m(r, 1)), tidy(m(r, 2)), tidy(m(r, 3))}));
  return rows;
}

ordered_json pose(const Eigen::Isometry3d& t) {
  const Eigen::Vector3d rpy = rpy_from_rotation(t.linear());
  const Eigen::Quaterniond q(t.linear());
  return ordered_json{{"position_m", vec(t.translation())},
                      {"rpy_deg", vec(rpy.unaryExpr([](double r) { return rad_to_deg(r); }))},
                      {"quaternion_xyzw", ordered_json::array({tidy(q.x()), tidy(q.y()), tidy(q.z()), tidy(q.w())})},
                      {"matrix", matrix(t)}};
}

ordered_json camera(const CameraCalibration& c, const Eigen::Isometry3d& optical_from_radar) {
  const PinholeIntrinsics& k = c.intrinsics;
  return ordered_json{{"intrinsics",
                       {{"width_px", k.width_px},
                        {"height_px", k.height_px},
                        {"fx_px", k.fx_px},
                        {"fy_px", k.fy_px},
                        {"cx_px", k.cx_px},
                        {"cy_px", k.cy_px},
                        {"hfov_deg", rad_to_deg(k.hfov_rad())},
                        {"vfov_deg", rad_to_deg(k.vfov_rad())},
                        {"distortion", "none"}}},
                      {"body_from_optical", pose(c.body_from_optical())},
                      {"optical_from_radar", pose(optical_from_radar)}};
}

}  // namespace

ordered_json frame_json(const sim::Simulator& simulator, const sim::SimulatedFrame& frame) {
  const SensorCalibration& cal = simulator.calibration();
  ordered_json j;
  j["frame"] = frame.radar.frame_index;
  j["time_s"] = frame.radar.time_s;
  j["scene"] = simulator.scene().name;
  j["seed"] = simulator.seed();
  j["conventions"] = {{"frames", "REP 103: body and radar x forward, y left, z up; optical z forward, x right, y down"},
                      {"transforms", "target_from_source maps source-frame points into the target frame"},
                      {"pixels", "OpenCV: pixel centres at integer coordinates"}};
  j["ego"] = {{"world_from_body", pose(frame.ego.world_from_body)},
              {"velocity_mps", vec(frame.ego.velocity_mps)},
              {"angular_velocity_radps", vec(frame.ego.angular_velocity_radps)}};
  j["radar"] = {{"world_from_radar", pose(frame.world_from_radar)},
                {"velocity_mps", vec(frame.radar_velocity_mps)},
                {"points", frame.radar.points.size()}};
  j["calibration"] = {{"body_from_radar", pose(cal.body_from_radar)},
                      {"thermal", camera(cal.thermal, cal.thermal_from_radar())},
                      {"camera", camera(cal.camera, cal.camera_from_radar())}};
  j["stats"] = {{"rays", frame.rays},
                {"hits", frame.hits},
                {"echoes", frame.detection.echoes},
                {"cells", frame.detection.cells},
                {"detected_cells", frame.detection.detected_cells},
                {"peaks", frame.detection.peaks},
                {"false_alarms", frame.detection.false_alarms},
                {"dropped_by_max_points", frame.detection.dropped}};
  // Per person its id (the `instance` of radar points and labels.png), what it is and does, and
  // its world-frame bounding box at this frame's pose: render/ boxes each person in one colour.
  const sim::World& world = simulator.world();
  const auto& people = simulator.scene().people;
  ordered_json people_json = ordered_json::array();
  for (size_t i = 0; i < world.person_count() && i < people.size(); ++i) {
    const sim::WorldBox& box = world.person_box(i);
    people_json.push_back({{"instance", i + 1},
                           {"kind", sim::to_string(people[i].kind)},
                           {"action", people[i].action},
                           {"box_world_m", {{"min", vec(box.min_m)}, {"max", vec(box.max_m)}}}});
  }
  j["people"] = std::move(people_json);
  // The scene's free-form tags (environment, motion, visibility, ...), for captions.
  ordered_json tags = ordered_json::object();
  for (const auto& [key, value] : simulator.scene().tags) tags[key] = value;
  j["scene_tags"] = std::move(tags);
  return j;
}

}  // namespace radar4d::app
