// Reads any mesh file assimp reads (glTF/GLB, OBJ, FBX, Collada, X, MD2, PLY, ...). The only
// place that includes assimp.
//
// load() gives a static TriangleMesh with the node hierarchy's transforms baked in (for the
// world); load_animated() keeps the hierarchy, the bones and the animation clips, and for
// keyframed MD2 files every frame (for people). Polygons are triangulated and each triangle
// keeps its material name. Axes: glTF files are turned from glTF's Y-up into REP 103 (x
// forward = glTF +Z, y left = glTF +X, z up = glTF +Y); every other format keeps its own
// frame, and the scene's transform places it.
#pragma once

#include <filesystem>
#include <string>

#include "sim/geometry/animated_mesh.hpp"
#include "sim/geometry/triangle_mesh.hpp"

namespace radar4d::sim {

class MeshLoader {
 public:
  // InputError naming the mesh file when assimp cannot read it or it holds no triangles.
  static TriangleMesh load(const std::filesystem::path& file);
  // The same, keeping what moves: the rest pose is the mesh as load() would place it (up to
  // the glTF axis turn, which is returned in model_from_file instead of applied).
  static AnimatedMesh load_animated(const std::filesystem::path& file);
  // The version the linked assimp reports, e.g. "assimp 5.2.4 (revision 0)" (Debian 12's 5.2.5
  // package reports 5.2.4), for result fingerprints.
  static std::string library_version();
};

}  // namespace radar4d::sim
