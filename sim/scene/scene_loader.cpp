#include "sim/scene/scene_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "core/error.hpp"
#include "core/rotation.hpp"
#include "sim/scene/yaml_reader.hpp"

#ifndef RADAR4D_SOURCE_ASSETS_DIR
#define RADAR4D_SOURCE_ASSETS_DIR "assets"
#endif

namespace radar4d::sim {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxFrames = 10'000'000;
constexpr int kMaxImageSide = 16384;

std::string indexed(const std::string& path, size_t index) { return path + "[" + std::to_string(index) + "]"; }

class SceneParser {
 public:
  SceneParser(const YamlDocument& doc, fs::path base_dir, fs::path assets_dir)
      : doc_(doc), base_dir_(std::move(base_dir)), assets_dir_(std::move(assets_dir)) {}

  Scene parse(const std::string& file) {
    Scene scene;
    scene.file = file;
    YamlMap root(doc_, doc_.root(), "");

    const YAML::Node version = root.required("version");
    if (yaml_integer(doc_, version, "version") != 1) {
      doc_.fail(version, "version: unsupported scene version '" + version.Scalar() + "' (this build reads 1)");
    }
    scene.version = 1;
    scene.name = root.get_string("name", fs::path(file).stem().string());
    check_name(root, scene.name);
    if (auto seed = root.optional("seed")) scene.seed = yaml_unsigned(doc_, *seed, "seed");
    scene.frames = root.get_int("frames", 10);
    if (scene.frames < 1 || scene.frames > kMaxFrames) {
      doc_.fail(*root.optional("frames"), "frames: must lie in [1, " + std::to_string(kMaxFrames) + "]");
    }
    scene.frame_rate_hz = root.get_double("frame_rate_hz", 10.0);
    if (!(scene.frame_rate_hz > 0 && scene.frame_rate_hz <= 1000)) {
      doc_.fail(*root.optional("frame_rate_hz"), "frame_rate_hz: must lie in (0, 1000]");
    }
    scene.ambient_c = root.get_double("ambient_c", 15.0);
    if (scene.ambient_c < -60 || scene.ambient_c > 60) {
      doc_.fail(*root.optional("ambient_c"), "ambient_c: must lie in [-60, 60] °C");
    }
    if (auto tags = root.optional("tags")) parse_tags(*tags, scene);
    if (auto materials = root.optional("materials")) parse_materials(*materials, scene.materials);
    if (auto world = root.optional("world")) parse_world(*world, scene);
    if (auto ego = root.optional("ego")) scene.ego = parse_ego(*ego);
    if (auto sensors = root.optional("sensors")) parse_sensors(*sensors, scene.sensors);
    if (auto people = root.optional("people")) parse_people(*people, scene);
    if (auto particles = root.optional("particles")) parse_particles(*particles, scene);
    root.finish();
    return scene;
  }

 private:
  void check_name(YamlMap& root, const std::string& name) {
    for (char c : name) {
      const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      if (!ok) {
        const auto node = root.optional("name");
        doc_.fail(node ? *node : doc_.root(),
                  "name: '" + name + "' may hold only letters, digits, '_', '-' and '.' (it names folders)");
      }
    }
  }

  void parse_tags(const YAML::Node& node, Scene& scene) {
    YamlMap tags(doc_, node, "tags");
    for (const auto& item : node) {
      const std::string key = item.first.Scalar();
      scene.tags[key] = yaml_string(doc_, item.second, "tags." + key);
      tags.optional(key);
    }
    tags.finish();
  }

  void parse_materials(const YAML::Node& node, MaterialTable& table) {
    YamlMap map(doc_, node, "materials");
    for (const auto& item : node) {
      const std::string name = item.first.Scalar();
      const std::string path = "materials." + name;
      map.optional(name);
      YamlMap entry(doc_, item.second, path);
      Material m;
      if (auto existing = table.find(name)) m = table.at(*existing);
      m.name = name;
      m.reflectivity = entry.get_double("reflectivity", m.reflectivity);
      m.specular_fraction = entry.get_double("specular_fraction", m.specular_fraction);
      m.specular_exponent = entry.get_double("specular_exponent", m.specular_exponent);
      if (entry.has("temperature_c")) m.temperature_c = entry.get_double("temperature_c", 0);
      m.ambient_offset_k = entry.get_double("ambient_offset_k", m.ambient_offset_k);
      m.emissivity = entry.get_double("emissivity", m.emissivity);
      entry.finish();
      if (!(m.reflectivity >= 0 && m.reflectivity <= 10)) doc_.fail(item.second, path + ".reflectivity: must lie in [0, 10]");
      if (!(m.specular_fraction >= 0 && m.specular_fraction <= 1))
        doc_.fail(item.second, path + ".specular_fraction: must lie in [0, 1]");
      if (!(m.specular_exponent >= 0 && m.specular_exponent <= 10000))
        doc_.fail(item.second, path + ".specular_exponent: must lie in [0, 10000]");
      if (!(m.emissivity >= 0 && m.emissivity <= 1)) doc_.fail(item.second, path + ".emissivity: must lie in [0, 1]");
      if (m.temperature_c && (*m.temperature_c < -100 || *m.temperature_c > 1500))
        doc_.fail(item.second, path + ".temperature_c: must lie in [-100, 1500] °C");
      table.set(m);
    }
    map.finish();
  }

  // A path relative to the scene file, or to the assets folder when it starts with "assets/".
  fs::path resolve_file(const YAML::Node& node, const std::string& what) {
    const std::string written = yaml_string(doc_, node, what);
    fs::path resolved;
    const fs::path as_path(written);
    if (as_path.is_absolute()) {
      resolved = as_path;
    } else if (written.rfind("assets/", 0) == 0) {
      resolved = assets_dir_ / written.substr(7);
    } else {
      resolved = base_dir_ / as_path;
    }
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec)) {
      doc_.fail(node, what + ": no such file '" + written + "' (looked for " + resolved.string() + ")");
    }
    return fs::absolute(resolved, ec).lexically_normal();
  }

  Transform parse_transform(const YAML::Node& node, const std::string& path) {
    YamlMap map(doc_, node, path);
    Transform t;
    t.position_m = map.get_vec3("position_m", t.position_m);
    t.rpy_deg = map.get_vec3("rpy_deg", t.rpy_deg);
    t.scale = parse_scale(map, path, t.scale);
    map.finish();
    return t;
  }

  Eigen::Vector3d parse_scale(YamlMap& map, const std::string& path, const Eigen::Vector3d& fallback) {
    auto node = map.optional("scale");
    if (!node) return fallback;
    Eigen::Vector3d scale = node->IsSequence() ? yaml_vec3(doc_, *node, path + ".scale")
                                               : Eigen::Vector3d::Constant(yaml_double(doc_, *node, path + ".scale"));
    if (!(scale.minCoeff() > 0)) doc_.fail(*node, path + ".scale: must be positive");
    return scale;
  }

  int material_index(const YAML::Node& node, const std::string& what, const MaterialTable& table) {
    const std::string name = yaml_string(doc_, node, what);
    auto index = table.find(name);
    if (!index) {
      std::string known;
      for (const auto& m : table.all()) known += (known.empty() ? "" : ", ") + m.name;
      doc_.fail(node, what + ": unknown material '" + name + "' (known: " + known + ")");
    }
    return *index;
  }

  void parse_world(const YAML::Node& node, Scene& scene) {
    const auto& list = yaml_sequence(doc_, node, "world");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string path = indexed("world", i);
      YamlMap map(doc_, list[i], path);
      WorldEntry entry;
      entry.line = YamlDocument::line_of(list[i]);
      const YAML::Node mesh = map.required("mesh");
      entry.mesh = resolve_file(mesh, path + ".mesh");
      entry.mesh_as_written = mesh.Scalar();
      entry.default_material = *scene.materials.find("concrete");
      if (auto material = map.optional("material")) {
        entry.default_material = material_index(*material, path + ".material", scene.materials);
      }
      if (auto transform = map.optional("transform")) entry.transform = parse_transform(*transform, path + ".transform");
      map.finish();
      scene.world.push_back(std::move(entry));
    }
  }

  PoseTrajectory parse_ego(const YAML::Node& node) {
    YamlMap map(doc_, node, "ego");
    const YAML::Node trajectory = map.required("trajectory");
    map.finish();
    const auto& list = yaml_sequence(doc_, trajectory, "ego.trajectory");
    if (list.size() == 0) doc_.fail(trajectory, "ego.trajectory: needs at least one entry");
    std::vector<PoseKey> keys;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string path = indexed("ego.trajectory", i);
      YamlMap key_map(doc_, list[i], path);
      PoseKey key;
      key.t_s = key_map.get_double("t_s", 0.0);
      key.position_m = key_map.get_vec3("position_m", key.position_m);
      const Eigen::Vector3d rpy_deg = key_map.get_vec3("rpy_deg", Eigen::Vector3d::Zero());
      key.rpy_rad = rpy_deg.unaryExpr([](double d) { return deg_to_rad(d); });
      key_map.finish();
      if (list.size() > 1 && !key_map.has("t_s")) doc_.fail(list[i], path + ": missing required key 't_s'");
      if (!keys.empty() && !(key.t_s > keys.back().t_s)) {
        doc_.fail(list[i], path + ".t_s: times must increase (" + std::to_string(key.t_s) + " after " +
                               std::to_string(keys.back().t_s) + ")");
      }
      keys.push_back(key);
    }
    return PoseTrajectory(std::move(keys));
  }

  void parse_radar(const YAML::Node& node, RadarSpec& radar) {
    YamlMap map(doc_, node, "sensors.radar");
    const std::string preset = map.get_string("preset", "hugin-a3");
    auto params = radar_preset(preset);
    if (!params) doc_.fail(*map.optional("preset"), "sensors.radar.preset: unknown preset '" + preset + "' (known: hugin-a3)");
    radar.params = *params;
    if (auto mount = map.optional("mount")) radar.mount = parse_transform(*mount, "sensors.radar.mount");
    for (const auto& field : radar_param_fields()) {
      auto value = map.optional(field.key);
      if (!value) continue;
      const std::string what = map.path_of(field.key);
      std::visit(
          [&](auto member) {
            using Member = std::remove_reference_t<decltype(radar.params.*member)>;
            if constexpr (std::is_same_v<Member, double>) {
              radar.params.*member = yaml_double(doc_, *value, what);
            } else if constexpr (std::is_same_v<Member, int>) {
              const long long v = yaml_integer(doc_, *value, what);
              if (v < 0 || v > std::numeric_limits<int>::max()) doc_.fail(*value, what + ": out of range");
              radar.params.*member = static_cast<int>(v);
            } else {
              radar.params.*member = yaml_bool(doc_, *value, what);
            }
          },
          field.member);
    }
    map.finish();
    if (auto problem = radar.params.validate()) {
      const YAML::Node& radar_map = node;
      const YAML::Node at = radar_map[problem->key];
      doc_.fail(at ? at : node, "sensors.radar." + problem->key + ": " + problem->message);
    }
  }

  void parse_camera(const YAML::Node& node, const std::string& path, CameraSpec& camera) {
    YamlMap map(doc_, node, path);
    camera.width_px = map.get_int("width_px", camera.width_px);
    camera.height_px = map.get_int("height_px", camera.height_px);
    camera.hfov_deg = map.get_double("hfov_deg", camera.hfov_deg);
    if (auto mount = map.optional("mount")) camera.mount = parse_transform(*mount, path + ".mount");
    map.finish();
    if (camera.width_px < 1 || camera.width_px > kMaxImageSide || camera.height_px < 1 ||
        camera.height_px > kMaxImageSide) {
      doc_.fail(node, path + ": width_px and height_px must lie in [1, " + std::to_string(kMaxImageSide) + "]");
    }
    if (!(camera.hfov_deg > 0 && camera.hfov_deg < 180)) {
      // At the value's own line when the scene gives it (the default always lies inside).
      const YAML::Node hfov = node["hfov_deg"];
      doc_.fail(hfov ? hfov : node, path + ".hfov_deg: must lie in (0, 180)");
    }
  }

  void parse_sensors(const YAML::Node& node, SensorRig& rig) {
    YamlMap map(doc_, node, "sensors");
    if (auto radar = map.optional("radar")) parse_radar(*radar, rig.radar);
    if (auto thermal = map.optional("thermal")) parse_camera(*thermal, "sensors.thermal", rig.thermal);
    if (auto camera = map.optional("camera")) parse_camera(*camera, "sensors.camera", rig.camera);
    map.finish();
  }

  void parse_people(const YAML::Node& node, Scene& scene) {
    const auto& list = yaml_sequence(doc_, node, "people");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string path = indexed("people", i);
      YamlMap map(doc_, list[i], path);
      PersonSpec person;
      person.line = YamlDocument::line_of(list[i]);
      const YAML::Node model = map.required("model");
      person.model = yaml_string(doc_, model, path + ".model");
      person.builtin = person.model == "humanoid";
      if (person.builtin) {
        person.mesh = builtin_humanoid_mesh(assets_dir_);
        std::error_code ec;
        if (!fs::is_regular_file(person.mesh, ec)) {
          doc_.fail(model, path + ".model: the built-in humanoid mesh is missing (" + person.mesh.string() + ")");
        }
      } else {
        person.mesh = resolve_file(model, path + ".model");
      }
      if (auto kind = map.optional("kind")) {
        const std::string value = yaml_string(doc_, *kind, path + ".kind");
        if (value == "person") person.kind = PersonKind::kPerson;
        else if (value == "dummy") person.kind = PersonKind::kDummy;
        else doc_.fail(*kind, path + ".kind: unknown kind '" + value + "' (expected person or dummy)");
      }
      if (auto height = map.optional("height_m")) {
        if (!person.builtin) doc_.fail(*height, path + ".height_m: applies to the built-in humanoid only (scale a mesh with 'scale')");
        person.height_m = yaml_double(doc_, *height, path + ".height_m");
        if (!(person.height_m >= 0.3 && person.height_m <= 3.0)) doc_.fail(*height, path + ".height_m: must lie in [0.3, 3.0]");
      }
      if (person.builtin) person.model_transform.scale = Eigen::Vector3d::Constant(person.height_m / kBuiltinHumanoidHeight_m);
      if (auto action = map.optional("action")) {
        person.action = yaml_string(doc_, *action, path + ".action");
        person.action_line = YamlDocument::line_of(*action);
        if (person.action.empty()) doc_.fail(*action, path + ".action: must not be empty");
      } else {
        person.action_line = person.line;
      }
      person.phase_s = map.get_double("phase_s", 0.0);
      if (auto rate = map.optional("keyframe_rate_hz")) {
        person.keyframe_rate_hz = yaml_double(doc_, *rate, path + ".keyframe_rate_hz");
        if (!(person.keyframe_rate_hz > 0 && person.keyframe_rate_hz <= 1000)) {
          doc_.fail(*rate, path + ".keyframe_rate_hz: must lie in (0, 1000]");
        }
      }
      if (!person.builtin) {
        person.model_transform.rpy_deg = map.get_vec3("rpy_deg", person.model_transform.rpy_deg);
        person.model_transform.scale = parse_scale(map, path, person.model_transform.scale);
      }
      std::optional<double> heading;
      if (auto h = map.optional("heading_deg")) {
        person.heading_deg = yaml_double(doc_, *h, path + ".heading_deg");
        heading = deg_to_rad(*person.heading_deg);
      }
      const auto position = map.optional("position_m");
      const auto path_node = map.optional("path");
      if (position && path_node) doc_.fail(*path_node, path + ": give either position_m or path, not both");
      if (!position && !path_node) doc_.fail(list[i], path + ": missing 'position_m' or 'path'");
      std::vector<PathKey> keys;
      if (position) {
        keys.push_back(PathKey{0.0, yaml_vec3(doc_, *position, path + ".position_m")});
      } else {
        keys = parse_path(*path_node, path + ".path");
      }
      map.finish();
      person.path = PathTrajectory(std::move(keys), heading);
      scene.people.push_back(std::move(person));
    }
  }

  std::vector<PathKey> parse_path(const YAML::Node& node, const std::string& path) {
    const auto& list = yaml_sequence(doc_, node, path);
    if (list.size() == 0) doc_.fail(node, path + ": needs at least one point");
    std::vector<PathKey> keys;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string item = indexed(path, i);
      YamlMap map(doc_, list[i], item);
      PathKey key;
      key.t_s = map.require_double("t_s");
      key.position_m = map.require_vec3("position_m");
      map.finish();
      if (!keys.empty() && !(key.t_s > keys.back().t_s)) {
        doc_.fail(list[i], item + ".t_s: times must increase (" + std::to_string(key.t_s) + " after " +
                               std::to_string(keys.back().t_s) + ")");
      }
      keys.push_back(key);
    }
    return keys;
  }

  void parse_particles(const YAML::Node& node, Scene& scene) {
    const auto& list = yaml_sequence(doc_, node, "particles");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string path = indexed("particles", i);
      YamlMap map(doc_, list[i], path);
      ParticleVolume volume;
      volume.line = YamlDocument::line_of(list[i]);
      const YAML::Node type = map.required("type");
      const std::string name = yaml_string(doc_, type, path + ".type");
      static const std::vector<std::pair<std::string, ParticleType>> types = {
          {"dust", ParticleType::kDust}, {"mist", ParticleType::kMist}, {"smoke", ParticleType::kSmoke},
          {"spray", ParticleType::kSpray}, {"rain", ParticleType::kRain}};
      auto found = std::find_if(types.begin(), types.end(), [&](const auto& t) { return t.first == name; });
      if (found == types.end()) {
        doc_.fail(type, path + ".type: unknown particle type '" + name + "' (expected dust, mist, smoke, spray or rain)");
      }
      volume.type = found->second;
      const YAML::Node box = map.required("box_m");
      YamlMap box_map(doc_, box, path + ".box_m");
      volume.box_min_m = box_map.require_vec3("min");
      volume.box_max_m = box_map.require_vec3("max");
      box_map.finish();
      for (int axis = 0; axis < 3; ++axis) {
        if (!(volume.box_max_m[axis] > volume.box_min_m[axis])) {
          doc_.fail(box, path + ".box_m: max must exceed min on every axis (axis " + std::string(1, "xyz"[axis]) +
                             ": min " + std::to_string(volume.box_min_m[axis]) + ", max " +
                             std::to_string(volume.box_max_m[axis]) + ")");
        }
      }
      if (auto density = map.optional("density")) {
        volume.density = yaml_double(doc_, *density, path + ".density");
        if (!(volume.density >= 0 && volume.density <= 1000)) doc_.fail(*density, path + ".density: must lie in [0, 1000]");
      }
      volume.velocity_mps = map.get_vec3("velocity_mps", volume.velocity_mps);
      map.finish();
      scene.particles.push_back(volume);
    }
  }

  const YamlDocument& doc_;
  fs::path base_dir_;
  fs::path assets_dir_;
};

}  // namespace

fs::path default_assets_dir() {
  if (const char* env = std::getenv("RADAR4D_ASSETS_DIR"); env && *env) return fs::path(env);
  // An installation: PREFIX/bin/radar4d beside PREFIX/share/radar4d/assets (none in a build tree).
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    fs::path installed = exe.parent_path().parent_path() / "share" / "radar4d" / "assets";
    if (fs::is_directory(installed, ec)) return installed;
  }
  return fs::path(RADAR4D_SOURCE_ASSETS_DIR);
}

fs::path builtin_humanoid_mesh(const fs::path& assets_dir) { return assets_dir / "people" / "humanoid.glb"; }

Scene load_scene_from_text(const std::string& yaml_text, const std::string& file_for_messages,
                           const fs::path& base_dir, const SceneLoadOptions& options) {
  const YamlDocument doc = YamlDocument::parse(yaml_text, file_for_messages);
  SceneParser parser(doc, base_dir, options.assets_dir.empty() ? default_assets_dir() : options.assets_dir);
  return parser.parse(file_for_messages);
}

Scene load_scene(const std::string& file, const SceneLoadOptions& options) {
  const YamlDocument doc = YamlDocument::load(file);
  std::error_code ec;
  const fs::path base_dir = fs::absolute(fs::path(file), ec).parent_path();
  SceneParser parser(doc, base_dir, options.assets_dir.empty() ? default_assets_dir() : options.assets_dir);
  return parser.parse(file);
}

}  // namespace radar4d::sim
