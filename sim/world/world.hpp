// The posed world: static meshes and people placed in the world frame and handed to the ray
// caster, with what a ray hit means for the radar (material, velocity, label). pose() moves the
// people to a time; only their own BVHs are rebuilt.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "sim/geometry/ray_caster.hpp"
#include "sim/scene/scene.hpp"

namespace radar4d::sim {

struct SurfacePoint {
  const Material* material = nullptr;
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // world frame
  std::uint16_t label = 0;                                  // PointLabel
  std::uint16_t instance = 0;                               // person id, 0 for the world
};

struct WorldBox {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

class World {
 public:
  // Loads every mesh (each file once). InputError naming the scene file and entry line when a
  // mesh cannot be read.
  World(const Scene& scene, const RayCasterOptions& caster_options);

  // Places the people at time t and rebuilds their BVHs.
  void pose(double t_s);

  const RayCaster& caster() const { return caster_; }
  SurfacePoint surface(const RayHit& hit) const;

  size_t person_count() const { return people_.size(); }
  // World-frame bounding box of person i at the last pose() time.
  const WorldBox& person_box(size_t i) const { return people_[i].box; }
  size_t static_triangle_count() const { return static_triangles_; }

 private:
  struct Object {
    std::vector<std::uint16_t> triangle_material;  // index into the scene's material table
    std::uint16_t label = 0;
    std::uint16_t instance = 0;
    int person = -1;  // index into people_, or −1 for the static world
  };
  struct Person {
    const PersonSpec* spec = nullptr;
    std::uint32_t object = 0;
    std::vector<Eigen::Vector3f> model_vertices_m;  // in the model frame, model transform applied
    std::vector<Eigen::Vector3f> world_vertices_m;
    Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
    WorldBox box{};
    Eigen::Affine3f world_from_model = Eigen::Affine3f::Identity();  // of the last pose
    bool posed = false;
  };

  const Scene& scene_;
  RayCaster caster_;
  std::vector<Object> objects_;  // by ray-caster object id
  std::vector<Person> people_;
  size_t static_triangles_ = 0;
};

}  // namespace radar4d::sim
