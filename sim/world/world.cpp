#include "sim/world/world.hpp"

#include <algorithm>
#include <cctype>
#include <string_view>
#include <array>
#include <map>

#include "core/error.hpp"
#include "core/radar_point.hpp"
#include "core/rotation.hpp"
#include "sim/geometry/mesh_loader.hpp"
#include "sim/scene/material_colors.hpp"

namespace radar4d::sim {
namespace {

std::vector<std::uint16_t> map_materials(const TriangleMesh& mesh, const MaterialTable& table, int fallback) {
  std::vector<std::uint16_t> by_name(mesh.material_names.size());
  for (size_t i = 0; i < by_name.size(); ++i) {
    by_name[i] = static_cast<std::uint16_t>(table.resolve_mesh_material(mesh.material_names[i]).value_or(fallback));
  }
  std::vector<std::uint16_t> per_triangle(mesh.triangle_count());
  for (size_t t = 0; t < per_triangle.size(); ++t) per_triangle[t] = by_name[mesh.triangle_material[t]];
  return per_triangle;
}

// The table colour of a material, for surfaces whose mesh does not say what they are.
std::array<float, 3> table_color(const Material& material) {
  return table_material_color(material.name).value_or(kUnknownMaterialColor);
}

// A placeholder material name: what exporters and assimp write when a mesh has no material.
bool is_placeholder_material(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.empty() || lower == "default" || lower == "defaultmaterial" || lower == "none";
}

// One colour per mesh material name. A mesh material keeps the file's own colour (the file
// says how the surface looks: the humanoid's skin, the mine's rock, a user's yellow paint).
// A placeholder ("default", assimp's "DefaultMaterial") that the table does not know takes the
// scene's material for the entry and its table colour: the scene author's `material: ground`
// on a grey primitive plane should look like ground.
std::vector<std::array<float, 3>> map_colors(const TriangleMesh& mesh, const MaterialTable& table, int fallback) {
  std::vector<std::array<float, 3>> colors(mesh.material_names.size());
  for (size_t i = 0; i < colors.size(); ++i) {
    const std::string& name = mesh.material_names[i];
    const bool known = table.resolve_mesh_material(name).has_value();
    if (!known && (is_placeholder_material(name) || i >= mesh.material_colors.size())) {
      colors[i] = table_color(table.at(fallback));
    } else if (i < mesh.material_colors.size()) {
      colors[i] = mesh.material_colors[i];
    } else {
      colors[i] = fallback_material_color(name);
    }
  }
  return colors;
}

}  // namespace

World::World(const Scene& scene, const RayCasterOptions& caster_options) : scene_(scene), caster_(caster_options) {
  std::map<std::filesystem::path, TriangleMesh> cache;
  auto load = [&](const std::filesystem::path& file, int line, const std::string& what) -> const TriangleMesh& {
    auto found = cache.find(file);
    if (found != cache.end()) return found->second;
    try {
      return cache.emplace(file, MeshLoader::load(file)).first->second;
    } catch (const InputError& e) {
      throw InputError(scene.file.string(), line, what + ": " + e.what());
    }
  };

  for (size_t i = 0; i < scene.world.size(); ++i) {
    const WorldEntry& entry = scene.world[i];
    const TriangleMesh& source = load(entry.mesh, entry.line, "world[" + std::to_string(i) + "].mesh");
    TriangleMesh placed = source;
    const Eigen::Affine3f world_from_mesh = entry.transform.matrix().cast<float>();
    for (auto& v : placed.vertices_m) v = world_from_mesh * v;
    const std::uint32_t id = caster_.add_static(placed);
    objects_.resize(id + 1);
    objects_[id].triangle_material = map_materials(source, scene.materials, entry.default_material);
    objects_[id].colors = map_colors(source, scene.materials, entry.default_material);
    objects_[id].triangle_color = source.triangle_material;
    static_triangles_ += placed.triangle_count();
  }

  const int clothing = scene.materials.find("clothing").value_or(0);
  const int dummy = scene.materials.find("dummy").value_or(clothing);
  people_.reserve(scene.people.size());
  for (size_t i = 0; i < scene.people.size(); ++i) {
    const PersonSpec& spec = scene.people[i];
    const std::string where = "people[" + std::to_string(i) + "]";
    auto& cached = people_meshes_[spec.mesh];
    if (!cached) {
      try {
        cached = std::make_unique<AnimatedMesh>(MeshLoader::load_animated(spec.mesh));
      } catch (const InputError& e) {
        throw InputError(scene.file.string(), spec.line, where + ".model: " + e.what());
      }
    }
    const AnimatedMesh& source = *cached;
    Person person;
    person.spec = &spec;
    person.skinner = std::make_unique<Skinner>(source, spec.keyframe_rate_hz);
    const std::optional<Motion> motion = person.skinner->find_motion(spec.action);
    if (!motion) {
      std::string clips;
      for (const std::string& name : person.skinner->motion_names()) clips += (clips.empty() ? "" : ", ") + name;
      throw InputError(scene.file.string(), spec.action_line,
                       where + ".action: '" + spec.action + "' is not a clip of " + spec.mesh.filename().string() +
                           " (it has: " + (clips.empty() ? "no clips" : clips) + "; 'stand' gives its rest pose)");
    }
    person.motion = *motion;
    // A dummy is person-shaped but does not move its limbs: it holds the pose at phase_s.
    person.limbs_move = spec.kind != PersonKind::kDummy && motion->duration_s > 0;
    person.model_from_mesh = spec.model_transform.matrix().cast<float>();
    person.triangles = source.mesh.triangles;
    const size_t n = source.mesh.vertices_m.size();
    person.mesh_vertices_m.resize(n);
    person.mesh_velocities_mps.assign(n, Eigen::Vector3f::Zero());
    person.world_vertices_m.resize(n);
    person.world_velocities_mps.assign(n, Eigen::Vector3f::Zero());
    person.skinner->pose(person.motion, spec.phase_s, person.mesh_vertices_m);
    for (size_t v = 0; v < n; ++v) person.world_vertices_m[v] = person.model_from_mesh * person.mesh_vertices_m[v];
    person.object = caster_.add_dynamic(person.world_vertices_m, person.triangles);
    objects_.resize(person.object + 1);
    Object& object = objects_[person.object];
    object.triangle_material = spec.kind == PersonKind::kDummy
                                   ? std::vector<std::uint16_t>(source.mesh.triangle_count(), static_cast<std::uint16_t>(dummy))
                                   : map_materials(source.mesh, scene.materials, clothing);
    if (spec.kind == PersonKind::kDummy) {
      object.colors = {table_color(scene.materials.at(dummy))};
      object.triangle_color.assign(source.mesh.triangle_count(), 0);
    } else {
      object.colors = map_colors(source.mesh, scene.materials, clothing);
      object.triangle_color = source.mesh.triangle_material;
    }
    object.label = static_cast<std::uint16_t>(PointLabel::kPerson);
    object.instance = static_cast<std::uint16_t>(i + 1);
    object.person = static_cast<int>(i);
    people_.push_back(std::move(person));
  }
  pose(0.0);
}

void World::pose(double t_s) {
  for (Person& person : people_) {
    // The heading is constant along a path segment, so the body frame translates: a vertex
    // moves with the path velocity plus its own velocity in the body frame, rotated.
    const PathSample sample = person.spec->path.at(t_s);
    Eigen::Affine3f world_from_model = Eigen::Affine3f::Identity();
    world_from_model.translate(sample.position_m.cast<float>());
    world_from_model.rotate(Eigen::AngleAxisf(static_cast<float>(sample.heading_rad), Eigen::Vector3f::UnitZ()));
    const double clip_time = person.limbs_move ? t_s + person.spec->phase_s : person.spec->phase_s;
    const Eigen::Vector3f path_velocity = sample.velocity_mps.cast<float>();
    const bool same_shape = person.posed && clip_time == person.clip_time_s;
    if (same_shape && person.world_from_model.matrix() == world_from_model.matrix()) {
      // Nothing moved: keep the BVH. Velocities still follow the path (a hold has none).
      for (size_t v = 0; v < person.world_velocities_mps.size(); ++v) {
        person.world_velocities_mps[v] = path_velocity + world_from_model.linear() * person.mesh_velocities_mps[v];
      }
      continue;
    }
    if (!same_shape) {
      std::vector<Eigen::Vector3f> skinned(person.mesh_vertices_m.size());
      if (person.limbs_move) {
        std::vector<Eigen::Vector3f> skinned_velocity(skinned.size());
        person.skinner->pose_with_velocity(person.motion, clip_time, skinned, skinned_velocity);
        const Eigen::Matrix3f linear = person.model_from_mesh.linear();
        for (size_t v = 0; v < skinned.size(); ++v) person.mesh_velocities_mps[v] = linear * skinned_velocity[v];
      } else {
        person.skinner->pose(person.motion, clip_time, skinned);
      }
      for (size_t v = 0; v < skinned.size(); ++v) person.mesh_vertices_m[v] = person.model_from_mesh * skinned[v];
    }
    person.posed = true;
    person.clip_time_s = clip_time;
    person.world_from_model = world_from_model;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    const Eigen::Matrix3f rotation = world_from_model.linear();
    for (size_t v = 0; v < person.mesh_vertices_m.size(); ++v) {
      person.world_vertices_m[v] = world_from_model * person.mesh_vertices_m[v];
      person.world_velocities_mps[v] = path_velocity + rotation * person.mesh_velocities_mps[v];
      lo = lo.cwiseMin(person.world_vertices_m[v].cast<double>());
      hi = hi.cwiseMax(person.world_vertices_m[v].cast<double>());
    }
    person.box = {lo, hi};
    caster_.update_vertices(person.object, person.world_vertices_m);
  }
  caster_.commit();
}

SurfacePoint World::surface(const RayHit& hit) const {
  const Object& object = objects_[hit.object];
  SurfacePoint out;
  out.material = &scene_.materials.at(object.triangle_material[hit.triangle]);
  out.color = object.colors[object.triangle_color[hit.triangle]];
  out.label = object.label;
  out.instance = object.instance;
  if (object.person >= 0) {
    // The velocity at the hit interpolates the triangle's vertex velocities (Embree's
    // barycentrics: p = (1 − u − v)·p0 + u·p1 + v·p2).
    const Person& person = people_[static_cast<size_t>(object.person)];
    const auto& triangle = person.triangles[hit.triangle];
    const auto& velocity = person.world_velocities_mps;
    const Eigen::Vector3f v = (1.0f - hit.u - hit.v) * velocity[triangle[0]] + hit.u * velocity[triangle[1]] +
                              hit.v * velocity[triangle[2]];
    out.velocity_mps = v.cast<double>();
  }
  return out;
}

}  // namespace radar4d::sim
