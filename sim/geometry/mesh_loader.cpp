#include "sim/geometry/mesh_loader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace radar4d::sim {

TriangleMesh MeshLoader::load(const std::filesystem::path& file) {
  Assimp::Importer importer;
  // Points and lines carry no surface for the radar: drop them.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                         aiProcess_SortByPType | aiProcess_FindInvalidData | aiProcess_ValidateDataStructure);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw InputError(file.string(), 0, std::string("cannot read mesh: ") + importer.GetErrorString());
  }

  TriangleMesh mesh;
  mesh.material_names.reserve(scene->mNumMaterials);
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) {
    aiString name;
    if (scene->mMaterials[i]->Get(AI_MATKEY_NAME, name) != AI_SUCCESS) name = "";
    mesh.material_names.emplace_back(name.C_Str());
  }
  if (mesh.material_names.empty()) mesh.material_names.emplace_back("");
  if (mesh.material_names.size() > std::numeric_limits<std::uint16_t>::max()) {
    throw InputError(file.string(), 0, "too many materials (more than 65535)");
  }

  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    if ((part->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    const size_t base = mesh.vertices_m.size();
    if (base + part->mNumVertices > std::numeric_limits<std::uint32_t>::max()) {
      throw InputError(file.string(), 0, "too many vertices (more than 2^32)");
    }
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw InputError(file.string(), 0, "vertex " + std::to_string(v) + " is not finite");
      }
      mesh.vertices_m.emplace_back(p.x, p.y, p.z);
    }
    const auto material = static_cast<std::uint16_t>(
        part->mMaterialIndex < mesh.material_names.size() ? part->mMaterialIndex : 0);
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.push_back({static_cast<std::uint32_t>(base + face.mIndices[0]),
                                static_cast<std::uint32_t>(base + face.mIndices[1]),
                                static_cast<std::uint32_t>(base + face.mIndices[2])});
      mesh.triangle_material.push_back(material);
    }
  }
  if (mesh.triangles.empty()) throw InputError(file.string(), 0, "the mesh holds no triangles");
  return mesh;
}

}  // namespace radar4d::sim
