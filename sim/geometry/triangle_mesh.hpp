// An indexed triangle mesh with a material name (and its colour) per triangle: what the mesh
// loader returns and the ray caster consumes. Vertices in metres, in whatever frame the owner says.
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
  // Base colour of each material name, linear RGB in [0, 1], for the color camera: the file's
  // own (glTF base colour, else diffuse colour), or a fallback by name when it gives none.
  // May be empty for meshes built by hand (then the fallback by name applies).
  std::vector<std::array<float, 3>> material_colors;

  size_t triangle_count() const { return triangles.size(); }
};

}  // namespace radar4d::sim
