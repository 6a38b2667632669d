// The scene, version 1 (scene-format.md), as loaded and validated: everything the simulator
// needs, with every default filled in. Paths are absolute; `line` fields keep the scene-file
// line of an entry so later errors (a mesh that fails to load) can point at it.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/motion/trajectory.hpp"
#include "sim/radar/radar_params.hpp"
#include "sim/scene/materials.hpp"

namespace radar4d::sim {

struct Transform {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();

  // parent_from_child = T · R(rpy) · S
  Eigen::Affine3d matrix() const;
  // The rigid part T · R(rpy), for mounts (which have no scale).
  Eigen::Isometry3d isometry() const;
};

struct WorldEntry {
  std::filesystem::path mesh;
  std::string mesh_as_written;  // the path as the scene file gives it, for messages
  int default_material = 0;     // index into Scene::materials
  Transform transform;
  int line = 0;
};

struct CameraSpec {
  int width_px = 640;
  int height_px = 512;
  double hfov_deg = 45.0;
  Transform mount;
};

struct RadarSpec {
  RadarParams params;
  Transform mount;
};

struct SensorRig {
  RadarSpec radar;
  CameraSpec thermal;  // FLIR AX5 class: 640×512, about 45°×37°
  CameraSpec camera{640, 512, 60.0, {}};
};

enum class PersonKind { kPerson, kDummy };

struct PersonSpec {
  std::string model;                // "humanoid" or the mesh path as written
  std::filesystem::path mesh;       // resolved mesh file
  bool builtin = false;             // the built-in humanoid
  PersonKind kind = PersonKind::kPerson;
  double height_m = 1.75;           // scales the built-in humanoid
  // stand | walk | run | crouch | lie (lie_supine) | lie_prone | lie_side | climb, or any
  // clip name of the mesh; checked against the mesh when the world loads it.
  std::string action = "stand";
  int action_line = 0;
  double phase_s = 0.0;             // start offset into the action's cycle
  double keyframe_rate_hz = 10.0;   // keyframed (MD2) meshes: frames per second
  PathTrajectory path;
  std::optional<double> heading_deg;  // as written, when the scene fixes the heading
  // For mesh models: applied in the model frame before the heading rotation.
  Transform model_transform;
  int line = 0;
};

enum class ParticleType { kDust, kMist, kSmoke, kSpray, kRain };

struct ParticleVolume {
  ParticleType type = ParticleType::kDust;
  Eigen::Vector3d box_min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_max_m = Eigen::Vector3d::Zero();
  double density = 1.0;
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  int line = 0;
};

struct Scene {
  std::filesystem::path file;  // the scene file as given on the command line
  int version = 1;
  std::string name;
  std::uint64_t seed = 0;
  int frames = 1;
  double frame_rate_hz = 10.0;
  std::map<std::string, std::string> tags;
  double ambient_c = 15.0;
  MaterialTable materials = MaterialTable::defaults();
  std::vector<WorldEntry> world;
  PoseTrajectory ego;
  SensorRig sensors;
  std::vector<PersonSpec> people;
  std::vector<ParticleVolume> particles;

  double frame_time_s(int frame) const { return frame / frame_rate_hz; }
};

const char* to_string(ParticleType type);
const char* to_string(PersonKind kind);

}  // namespace radar4d::sim
