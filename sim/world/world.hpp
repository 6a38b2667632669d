// The posed world: static meshes and people placed in the world frame and handed to the ray
// caster, with what a ray hit means for the radar (material, velocity, label). pose() moves the
// people to a time: each is skinned (or keyframed) at its clip time, placed along its path, and
// only its own BVH is refitted. Every vertex of a person has its own velocity: the path's plus
// the animation's (central difference of skinned positions), so limbs show micro-Doppler.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <map>
#include <memory>

#include "sim/geometry/animated_mesh.hpp"
#include "sim/geometry/ray_caster.hpp"
#include "sim/people/skinning.hpp"
#include "sim/scene/scene.hpp"

namespace radar4d::sim {

struct SurfacePoint {
  const Material* material = nullptr;
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // world frame
  std::uint16_t label = 0;                                  // PointLabel
  std::uint16_t instance = 0;                               // person id, 0 for the world
  // Base colour for the color camera, linear RGB in [0, 1]: the mesh file's colour where its
  // material name is in the material table, else the table colour of the material the triangle
  // takes (the scene entry's `material`, clothing for people, the dummy colour for a dummy).
  std::array<float, 3> color = {0.5f, 0.5f, 0.5f};
};

struct WorldBox {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

class World {
 public:
  // Loads every mesh (each file once). InputError naming the scene file and entry line when a
  // mesh cannot be read or a person's action is not a clip of its mesh.
  World(const Scene& scene, const RayCasterOptions& caster_options);

  // Places the people at time t and rebuilds their BVHs.
  void pose(double t_s);

  const RayCaster& caster() const { return caster_; }
  SurfacePoint surface(const RayHit& hit) const;

  size_t person_count() const { return people_.size(); }
  // World-frame bounding box of person i at the last pose() time.
  const WorldBox& person_box(size_t i) const { return people_[i].box; }
  // World-frame vertices of person i at the last pose() time (the mesh the rays see), and
  // their world-frame velocities.
  std::span<const Eigen::Vector3f> person_world_vertices(size_t i) const { return people_[i].world_vertices_m; }
  std::span<const Eigen::Vector3f> person_world_velocities(size_t i) const { return people_[i].world_velocities_mps; }
  // The motion person i plays (its clip name, loop duration).
  const Motion& person_motion(size_t i) const { return people_[i].motion; }
  size_t static_triangle_count() const { return static_triangles_; }

 private:
  struct Object {
    std::vector<std::uint16_t> triangle_material;  // index into the scene's material table
    std::vector<std::uint16_t> triangle_color;     // index into colors
    std::vector<std::array<float, 3>> colors;      // linear RGB, one per mesh material
    std::uint16_t label = 0;
    std::uint16_t instance = 0;
    int person = -1;  // index into people_, or −1 for the static world
  };
  struct Person {
    const PersonSpec* spec = nullptr;
    std::uint32_t object = 0;
    std::unique_ptr<Skinner> skinner;
    Motion motion;
    bool limbs_move = false;  // false for a dummy and for motions that do not move
    Eigen::Affine3f model_from_mesh = Eigen::Affine3f::Identity();  // the person's model transform
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<Eigen::Vector3f> mesh_vertices_m, mesh_velocities_mps;  // skinned, mesh frame
    std::vector<Eigen::Vector3f> world_vertices_m, world_velocities_mps;
    WorldBox box{};
    Eigen::Affine3f world_from_model = Eigen::Affine3f::Identity();  // of the last pose
    double clip_time_s = 0.0;                                         // of the last pose
    bool posed = false;
  };

  const Scene& scene_;
  std::map<std::filesystem::path, std::unique_ptr<AnimatedMesh>> people_meshes_;  // by file, shared
  RayCaster caster_;
  std::vector<Object> objects_;  // by ray-caster object id
  std::vector<Person> people_;
  size_t static_triangles_ = 0;
};

}  // namespace radar4d::sim
