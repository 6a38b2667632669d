// The ray caster: a batch API over Embree 3, and the only place that includes Embree.
//
// Static meshes (the world) are built into one BVH once. Each dynamic object (a person) has a
// BVH of its own that is rebuilt from updated vertices, and a top level instances them all,
// so a moving person never rebuilds the world. All instances use the identity transform: every
// vertex is given in the world frame, and hits are reported in it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include "sim/geometry/triangle_mesh.hpp"

namespace radar4d::sim {

struct Ray {
  Eigen::Vector3f origin_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f direction = Eigen::Vector3f::UnitX();  // unit length: t is then in metres
  float t_min_m = 0.0f;
  float t_max_m = std::numeric_limits<float>::infinity();
};

struct RayHit {
  static constexpr std::uint32_t kNoObject = 0xFFFFFFFFu;
  float t_m = std::numeric_limits<float>::infinity();  // +inf on a miss
  std::uint32_t object = kNoObject;                     // id given by add_static / add_dynamic
  std::uint32_t triangle = 0;                           // triangle index within the object
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();     // unit geometric normal, world frame
  float u = 0.0f;                                       // barycentrics of the hit
  float v = 0.0f;

  bool hit() const { return object != kNoObject; }
};

struct RayCasterOptions {
  int threads = 0;   // 0: Embree's default (all cores)
  std::string isa;   // e.g. "avx2" to pin the code path; empty: the best this CPU has
};

class RayCaster {
 public:
  explicit RayCaster(const RayCasterOptions& options = {});
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Geometry that never changes, vertices in the world frame. Returns the object id.
  std::uint32_t add_static(const TriangleMesh& mesh);
  // Geometry whose vertices change per frame (same count and triangles every time).
  std::uint32_t add_dynamic(std::span<const Eigen::Vector3f> vertices_m,
                            std::span<const std::array<std::uint32_t, 3>> triangles);
  void update_vertices(std::uint32_t object, std::span<const Eigen::Vector3f> vertices_m);

  // Builds what changed since the last commit. Must precede intersect() after any change.
  void commit();

  // Closest hit of every ray, written by ray index into hits (same size as rays). Parallel
  // over fixed blocks of 1024 rays; the result does not depend on the thread count.
  void intersect(std::span<const Ray> rays, std::span<RayHit> hits) const;

  size_t object_count() const;
  // "Embree 3.13.5 (isa avx2)" for result fingerprints.
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace radar4d::sim
