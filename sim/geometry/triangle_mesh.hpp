// An indexed triangle mesh with a material name per triangle: what the mesh loader returns
// and the ray caster consumes. Vertices in metres, in whatever frame the owner says.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace radar4d::sim {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices_m;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint16_t> triangle_material;  // index into material_names, one per triangle
  std::vector<std::string> material_names;       // the mesh file's own names

  size_t triangle_count() const { return triangles.size(); }
};

}  // namespace radar4d::sim
