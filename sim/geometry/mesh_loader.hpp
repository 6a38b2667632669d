// Reads any mesh file assimp reads (glTF/GLB, OBJ, FBX, Collada, X, MD2, PLY, ...) into a
// TriangleMesh: the node hierarchy's transforms are baked in, polygons are triangulated, and
// each triangle keeps its material name. No axis conversion: a file's own frame is kept, and
// the scene's transform places it. The only place that includes assimp.
#pragma once

#include <filesystem>

#include "sim/geometry/triangle_mesh.hpp"

namespace radar4d::sim {

class MeshLoader {
 public:
  // InputError naming the mesh file when assimp cannot read it or it holds no triangles.
  static TriangleMesh load(const std::filesystem::path& file);
};

}  // namespace radar4d::sim
