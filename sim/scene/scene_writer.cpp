// resolved_scene_yaml(): the scene with every default filled in, for DIR/scene.yaml.
#include <yaml-cpp/yaml.h>

#include <charconv>

#include "core/rotation.hpp"
#include "sim/scene/scene_loader.hpp"

namespace radar4d::sim {
namespace {

// Shortest decimal text that reads back to the same double.
std::string number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

YAML::Emitter& vec3(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Flow << YAML::BeginSeq << number(v.x()) << number(v.y()) << number(v.z()) << YAML::EndSeq;
  return out;
}

void transform(YAML::Emitter& out, const Transform& t) {
  out << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "position_m" << YAML::Value;
  vec3(out, t.position_m);
  out << YAML::Key << "rpy_deg" << YAML::Value;
  vec3(out, t.rpy_deg);
  out << YAML::Key << "scale" << YAML::Value;
  vec3(out, t.scale);
  out << YAML::EndMap;
}

void camera(YAML::Emitter& out, const CameraSpec& c) {
  out << YAML::BeginMap;
  out << YAML::Key << "width_px" << YAML::Value << c.width_px;
  out << YAML::Key << "height_px" << YAML::Value << c.height_px;
  out << YAML::Key << "hfov_deg" << YAML::Value << number(c.hfov_deg);
  out << YAML::Key << "mount" << YAML::Value;
  transform(out, c.mount);
  out << YAML::EndMap;
}

}  // namespace

std::string resolved_scene_yaml(const Scene& scene) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "version" << YAML::Value << scene.version;
  out << YAML::Key << "name" << YAML::Value << scene.name;
  out << YAML::Key << "seed" << YAML::Value << scene.seed;
  out << YAML::Key << "frames" << YAML::Value << scene.frames;
  out << YAML::Key << "frame_rate_hz" << YAML::Value << number(scene.frame_rate_hz);
  out << YAML::Key << "ambient_c" << YAML::Value << number(scene.ambient_c);
  out << YAML::Key << "tags" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [key, value] : scene.tags) out << YAML::Key << key << YAML::Value << value;
  out << YAML::EndMap;

  out << YAML::Key << "materials" << YAML::Value << YAML::BeginMap;
  for (const auto& m : scene.materials.all()) {
    out << YAML::Key << m.name << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "reflectivity" << YAML::Value << number(m.reflectivity);
    out << YAML::Key << "specular_fraction" << YAML::Value << number(m.specular_fraction);
    out << YAML::Key << "specular_exponent" << YAML::Value << number(m.specular_exponent);
    if (m.temperature_c) out << YAML::Key << "temperature_c" << YAML::Value << number(*m.temperature_c);
    out << YAML::Key << "ambient_offset_k" << YAML::Value << number(m.ambient_offset_k);
    out << YAML::Key << "emissivity" << YAML::Value << number(m.emissivity);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;

  out << YAML::Key << "world" << YAML::Value << YAML::BeginSeq;
  for (const auto& entry : scene.world) {
    out << YAML::BeginMap;
    out << YAML::Key << "mesh" << YAML::Value << entry.mesh.string();
    out << YAML::Key << "material" << YAML::Value << scene.materials.at(entry.default_material).name;
    out << YAML::Key << "transform" << YAML::Value;
    transform(out, entry.transform);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;

  out << YAML::Key << "ego" << YAML::Value << YAML::BeginMap << YAML::Key << "trajectory" << YAML::Value
      << YAML::BeginSeq;
  for (const auto& key : scene.ego.keys()) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "t_s" << YAML::Value << number(key.t_s);
    out << YAML::Key << "position_m" << YAML::Value;
    vec3(out, key.position_m);
    out << YAML::Key << "rpy_deg" << YAML::Value;
    vec3(out, key.rpy_rad.unaryExpr([](double r) { return rad_to_deg(r); }));
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;

  out << YAML::Key << "sensors" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "radar" << YAML::Value << YAML::BeginMap;
  const RadarParams& radar = scene.sensors.radar.params;
  out << YAML::Key << "preset" << YAML::Value << radar.preset;
  out << YAML::Key << "mount" << YAML::Value;
  transform(out, scene.sensors.radar.mount);
  for (const auto& field : radar_param_fields()) {
    out << YAML::Key << std::string(field.key) << YAML::Value;
    std::visit(
        [&](auto member) {
          using Member = std::remove_cvref_t<decltype(radar.*member)>;
          if constexpr (std::is_same_v<Member, double>) out << number(radar.*member);
          else out << radar.*member;
        },
        field.member);
  }
  out << YAML::EndMap;
  out << YAML::Key << "thermal" << YAML::Value;
  camera(out, scene.sensors.thermal);
  out << YAML::Key << "camera" << YAML::Value;
  camera(out, scene.sensors.camera);
  out << YAML::EndMap;

  out << YAML::Key << "people" << YAML::Value << YAML::BeginSeq;
  for (const auto& person : scene.people) {
    out << YAML::BeginMap;
    out << YAML::Key << "model" << YAML::Value << (person.builtin ? std::string("humanoid") : person.mesh.string());
    out << YAML::Key << "kind" << YAML::Value << to_string(person.kind);
    if (person.builtin) {
      out << YAML::Key << "height_m" << YAML::Value << number(person.height_m);
    } else {
      out << YAML::Key << "rpy_deg" << YAML::Value;
      vec3(out, person.model_transform.rpy_deg);
      out << YAML::Key << "scale" << YAML::Value;
      vec3(out, person.model_transform.scale);
    }
    out << YAML::Key << "action" << YAML::Value << person.action;
    out << YAML::Key << "phase_s" << YAML::Value << number(person.phase_s);
    out << YAML::Key << "keyframe_rate_hz" << YAML::Value << number(person.keyframe_rate_hz);
    if (person.heading_deg) out << YAML::Key << "heading_deg" << YAML::Value << number(*person.heading_deg);
    out << YAML::Key << "path" << YAML::Value << YAML::BeginSeq;
    for (const auto& key : person.path.keys()) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "t_s" << YAML::Value << number(key.t_s);
      out << YAML::Key << "position_m" << YAML::Value;
      vec3(out, key.position_m);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq;

  out << YAML::Key << "particles" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : scene.particles) {
    out << YAML::BeginMap;
    out << YAML::Key << "type" << YAML::Value << to_string(p.type);
    out << YAML::Key << "box_m" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "min" << YAML::Value;
    vec3(out, p.box_min_m);
    out << YAML::Key << "max" << YAML::Value;
    vec3(out, p.box_max_m);
    out << YAML::EndMap;
    out << YAML::Key << "density" << YAML::Value << number(p.density);
    out << YAML::Key << "velocity_mps" << YAML::Value;
    vec3(out, p.velocity_mps);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace radar4d::sim
