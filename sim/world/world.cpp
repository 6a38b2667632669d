#include "sim/world/world.hpp"

#include <map>

#include "core/error.hpp"
#include "core/radar_point.hpp"
#include "core/rotation.hpp"
#include "sim/geometry/mesh_loader.hpp"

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
    static_triangles_ += placed.triangle_count();
  }

  const int clothing = scene.materials.find("clothing").value_or(0);
  const int dummy = scene.materials.find("dummy").value_or(clothing);
  people_.reserve(scene.people.size());
  for (size_t i = 0; i < scene.people.size(); ++i) {
    const PersonSpec& spec = scene.people[i];
    const TriangleMesh& source = load(spec.mesh, spec.line, "people[" + std::to_string(i) + "].model");
    Person person;
    person.spec = &spec;
    const Eigen::Affine3f model = spec.model_transform.matrix().cast<float>();
    person.model_vertices_m.reserve(source.vertices_m.size());
    for (const auto& v : source.vertices_m) person.model_vertices_m.push_back(model * v);
    person.world_vertices_m = person.model_vertices_m;
    person.object = caster_.add_dynamic(person.world_vertices_m, source.triangles);
    objects_.resize(person.object + 1);
    Object& object = objects_[person.object];
    object.triangle_material = spec.kind == PersonKind::kDummy
                                   ? std::vector<std::uint16_t>(source.triangle_count(), static_cast<std::uint16_t>(dummy))
                                   : map_materials(source, scene.materials, clothing);
    object.label = static_cast<std::uint16_t>(PointLabel::kPerson);
    object.instance = static_cast<std::uint16_t>(i + 1);
    object.person = static_cast<int>(i);
    people_.push_back(std::move(person));
  }
  pose(0.0);
}

void World::pose(double t_s) {
  for (Person& person : people_) {
    // The heading is constant along a path segment, so the body translates rigidly: every
    // vertex moves with the path velocity.
    const PathSample sample = person.spec->path.at(t_s);
    Eigen::Affine3f world_from_model = Eigen::Affine3f::Identity();
    world_from_model.translate(sample.position_m.cast<float>());
    world_from_model.rotate(Eigen::AngleAxisf(static_cast<float>(sample.heading_rad), Eigen::Vector3f::UnitZ()));
    person.velocity_mps = sample.velocity_mps;
    // A person who has not moved keeps its BVH: nothing to rebuild.
    if (person.posed && person.world_from_model.matrix() == world_from_model.matrix()) continue;
    person.posed = true;
    person.world_from_model = world_from_model;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (size_t v = 0; v < person.model_vertices_m.size(); ++v) {
      person.world_vertices_m[v] = world_from_model * person.model_vertices_m[v];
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
  out.label = object.label;
  out.instance = object.instance;
  if (object.person >= 0) out.velocity_mps = people_[static_cast<size_t>(object.person)].velocity_mps;
  return out;
}

}  // namespace radar4d::sim
